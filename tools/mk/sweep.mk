# tools/mk/sweep.mk - parameter sweeps over vigil-sim runs (tools/vigil-sweep).
#
#   make sweep SWEEP=host_sim/sweeps/team.ini   runs, CSVs and figures in out/sweeps/team/
#   make sweep SWEEP=... SWEEP_JOBS=1           fewer parallel runs (default: nproc)
#
# A sweep resumes: run it again after an interruption and only the runs
# that had not finished are done; a finished sweep does no work.

SWEEP ?=
SWEEP_JOBS ?=
SWEEP_OUT ?= out/sweeps
EXTRA_PHONY += sweep

sweep: sim-build ## parameter sweep SWEEP=host_sim/sweeps/NAME.ini: parallel, resumable; runs.csv, summary.csv (95 % t intervals), PNGs in out/sweeps/NAME/
	@if [ -z "$(SWEEP)" ]; then echo "make sweep: give SWEEP=host_sim/sweeps/NAME.ini (one of: $(notdir $(filter-out %_base.ini,$(wildcard host_sim/sweeps/*.ini))))" >&2; exit 2; fi
	@tools/vigil-sweep $(SWEEP) --sim $(SIM_DIR)/vigil-sim --out $(SWEEP_OUT) $(if $(SWEEP_JOBS),--jobs $(SWEEP_JOBS))
