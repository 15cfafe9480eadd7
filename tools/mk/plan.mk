# Coverage planner (plan): benchmark and figures. Included by the Makefile.
