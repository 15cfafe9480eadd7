# tools/mk/swarm.mk - swarm.gif, the animation of a run (tools/plot_swarm.sh,
# called by tools/plot_sim.sh after every make sim), and its checker.
#
#   make sim                      also writes out/<scenario>/swarm.gif
#   make sim-frame FRAME=K        frame K of it as out/<scenario>/swarm_K.png
#   build/rel/gifcheck FILE.gif   structure and LZW data of every frame

GIFCHECK := $(BUILD)/rel/gifcheck
ALL_EXTRA += $(GIFCHECK)
EXTRA_PHONY += sim-frame

$(GIFCHECK): $(BUILD)/rel/obj/tools/gifcheck.o
	$(CC) $(HOST_REL) $^ -o $@

# test-sim checks swarm.gif with it (tests/sim/test_gif.sh)
test-sim: $(GIFCHECK)

FRAME ?= 1
sim-frame: deps-sim ## frame FRAME of the last make sim's swarm.gif as out/<scenario>/swarm_FRAME.png
	@n=out/$(basename $(notdir $(SIM_SCENARIO))); \
	  [ -f $$n/swarm.txt ] || { echo "sim-frame: no $$n/swarm.txt: run make sim first"; exit 1; }; \
	  tools/plot_swarm.sh $$n --frame $(FRAME) $$n/swarm_$(FRAME).png
