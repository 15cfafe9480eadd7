# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/bench.mk - benchmarks (tools/bench/). Each prints its table and
# exits non-zero when a target it holds is missed. Instruction counts:
# callgrind on the host, QEMU -icount on the target.
##@ Benchmarks

ICOUNT ?= -icount shift=0,sleep=off
PLAN_ICOUNT ?= $(ICOUNT)
POLY_ICOUNT ?= $(ICOUNT)
EXTRA_PHONY += bench-core bench-wire bench-plan bench-poly check-baseline bench-grid bench-grid-check \
  grid-check check-limits bench-sim bench-dist radio-table

# ---- the patrol core: frames, fusion, division, agent step -------------------

BENCH_CORE_HOST := $(BUILD)/rel/bench_core
BENCH_CORE_ARM  := $(BUILD)/arm/bench_core.elf
BENCH_WIRE_HOST := $(BUILD)/rel/bench_wire
BENCH_WIRE_ARM  := $(BUILD)/arm/bench_wire.elf
$(eval $(call rel_tool,$(BENCH_CORE_HOST),tools/bench/bench_core.c))
$(eval $(call rel_tool,$(BENCH_WIRE_HOST),tools/bench/bench_wire.c))
$(eval $(call arm_runner_elf,$(BENCH_CORE_ARM),$(BUILD)/arm/obj/tools/bench/bench_core.o))
$(eval $(call arm_runner_elf,$(BENCH_WIRE_ARM),$(BUILD)/arm/obj/tools/bench/bench_wire.o))

# $(call bench_ops,HOST_BIN,TARGET_ELF): instructions per call of every op
# a tools/bench/bench_main.h benchmark lists; host by callgrind (collecting
# only inside op_<name>), target by the benchmark itself under QEMU -icount.
define bench_ops
	@mkdir -p $(BUILD)/bench
	@$(1) list | grep -v '	' || true
	@echo "host (x86-64, -O2 core, callgrind instructions per call):"
	@$(1) list | grep '	' | while IFS='	' read -r op what; do \
	  out=$(BUILD)/bench/callgrind.$$op; \
	  n=$$(valgrind --tool=callgrind --callgrind-out-file=$$out \
	       --toggle-collect=op_$$op $(1) $$op 2>/dev/null) || exit 1; \
	  ir=$$(awk '/^summary:/ { print $$2 }' $$out); \
	  awk -v op="$$op" -v ir="$$ir" -v n="$$n" -v what="$$what" \
	    'BEGIN { printf "host   %-15s %8.0f  %s\n", op, ir / n, what }'; \
	done
	@timeout $(QEMU_TIMEOUT) $(QEMU_RUN) $(ICOUNT) -kernel $(2) </dev/null | \
	  grep -v '^frames:'
endef

bench-wire: deps-all $(BENCH_WIRE_HOST) $(BENCH_WIRE_ARM) ## instructions per call of fusion and frame encode/decode (callgrind, QEMU -icount)
	$(call bench_ops,$(BENCH_WIRE_HOST),$(BENCH_WIRE_ARM))

bench-core: deps-all bench-wire $(BENCH_CORE_HOST) $(BENCH_CORE_ARM) ## instructions per call: division, fusion, agent step, frames (+/- MAC), host and target
	$(call bench_ops,$(BENCH_CORE_HOST),$(BENCH_CORE_ARM))
	@$(MAKE) --no-print-directory size | grep -E 'patrol core|largest|^ +[0-9]+ +static' | head -6

# ---- the coverage planners: rectangles, then polygons against the baseline ---
#
# bench-plan: cells, turns, L, L_opt, Q, time cost, the area clearance leaves
# uncovered, instruction counts for the rectangle planner, then bench-poly:
# per polygon case Q, time cost, cells, turns, spurs, instructions, with the
# baseline (tools/baselines/poly_baseline.c) completed to equal coverage
# beside them, then the core unrepaired beside the baseline as planned.
# POLY_VS_BASELINE: gate (default) fails on every missed target; report
# prints the misses against the completed baseline (mean T, share of random
# layouts at or below it, none over 3 %) without failing on them, and still
# fails on the M4 budget and on the floor (Q and T no worse than recorded in
# tools/bench/bench_poly.c).

PLAN_BENCH_HOST := $(BUILD)/rel/bench_plan
PLAN_BENCH_ARM  := $(BUILD)/arm/bench_plan.elf
PLAN_BENCH_DIR  := $(BUILD)/bench-plan
POLY_BENCH_HOST := $(BUILD)/rel/bench_poly
POLY_BENCH_ARM  := $(BUILD)/arm/bench_poly.elf
POLY_BENCH_DIR  := $(BUILD)/bench-poly
POLY_VS_BASELINE ?= gate
ALL_EXTRA += $(POLY_BENCH_HOST)

$(eval $(call rel_tool,$(PLAN_BENCH_HOST),tools/bench/bench_plan.c))
$(eval $(call rel_tool,$(POLY_BENCH_HOST),tools/bench/bench_poly.c tools/bench/poly_cover.c \
  tools/baselines/poly_baseline.c))

# make test runs it (tests.mk): the named cases and the first 8 random layouts
check-baseline: deps-host $(POLY_BENCH_HOST) ## the baseline's coverage completion: no open cell uncovered beyond its bound, no path through an obstacle (named cases, 8 random layouts)
	@$(POLY_BENCH_HOST) check 8

$(BUILD)/arm/obj/tools/bench/bench_plan_arm.o: tools/bench/bench_plan.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_TEST) -DBENCH_PLAN_TARGET $(TOOL_INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/obj/tools/bench/bench_poly_arm.o: tools/bench/bench_poly.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_TEST) -DBENCH_POLY_TARGET $(TOOL_INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@
$(eval $(call arm_runner_elf,$(PLAN_BENCH_ARM),$(BUILD)/arm/obj/tools/bench/bench_plan_arm.o))
$(eval $(call arm_runner_elf,$(POLY_BENCH_ARM),$(BUILD)/arm/obj/tools/bench/bench_poly_arm.o))

bench-plan: deps-all $(PLAN_BENCH_HOST) $(PLAN_BENCH_ARM) $(POLY_BENCH_HOST) $(POLY_BENCH_ARM) ## planner tables, rectangles then polygons (with the baseline): cells, turns, L, Q, time cost, instructions host/M4; fails on a missed target
	@mkdir -p $(PLAN_BENCH_DIR); rm -f $(PLAN_BENCH_DIR)/host.txt $(PLAN_BENCH_DIR)/failed
	@echo "bench-plan: target counts (QEMU mps2-an386 $(PLAN_ICOUNT))"
	@timeout $(QEMU_TIMEOUT) $(QEMU_RUN) $(PLAN_ICOUNT) -kernel $(PLAN_BENCH_ARM) \
	  </dev/null >$(PLAN_BENCH_DIR)/target.txt || \
	  { echo "bench-plan: target run failed"; cat $(PLAN_BENCH_DIR)/target.txt; exit 1; }
	@echo "bench-plan: host counts (callgrind, instructions inside vigil_plan)"
	@for c in $$($(PLAN_BENCH_HOST) cases); do for m in paper merged; do \
	  valgrind --tool=callgrind --toggle-collect=vigil_plan \
	    --callgrind-out-file=$(PLAN_BENCH_DIR)/cg.$$c.$$m \
	    $(PLAN_BENCH_HOST) one $$c $$m >$(PLAN_BENCH_DIR)/one.$$c.$$m 2>/dev/null || exit 1; \
	  tot=$$(awk '/^(summary|totals):/ { print $$2; exit }' $(PLAN_BENCH_DIR)/cg.$$c.$$m); \
	  n=$$(awk '{ print $$4 }' $(PLAN_BENCH_DIR)/one.$$c.$$m); \
	  echo "$$c $$m $$((tot / n))" >>$(PLAN_BENCH_DIR)/host.txt; \
	done; done
	@echo
	@$(PLAN_BENCH_HOST) table $(PLAN_BENCH_DIR)/host.txt $(PLAN_BENCH_DIR)/target.txt || \
	  touch $(PLAN_BENCH_DIR)/failed
	@echo "(random: means per planned layout; instructions include the cost of the"
	@echo " disconnected layouts' failed attempts; $$(grep '^#' $(PLAN_BENCH_DIR)/target.txt | sed 's/^# //'))"
	@$(MAKE) --no-print-directory bench-poly || touch $(PLAN_BENCH_DIR)/failed
	@if [ -e $(PLAN_BENCH_DIR)/failed ]; then echo "bench-plan: FAILED"; exit 1; fi

bench-poly: deps-all $(POLY_BENCH_HOST) $(POLY_BENCH_ARM) ## polygon planner vs the Fields2Cover-style baseline: Q, time cost, cells, turns, instructions host/M4
	@mkdir -p $(POLY_BENCH_DIR); rm -f $(POLY_BENCH_DIR)/host.txt
	@echo "bench-poly: target counts (QEMU mps2-an386 $(POLY_ICOUNT))"
	@timeout $(QEMU_TIMEOUT) $(QEMU_RUN) $(POLY_ICOUNT) -kernel $(POLY_BENCH_ARM) \
	  </dev/null >$(POLY_BENCH_DIR)/target.txt || \
	  { echo "bench-poly: target run failed"; cat $(POLY_BENCH_DIR)/target.txt; exit 1; }
	@echo "bench-poly: host counts (callgrind, instructions inside the sweep method, vigil_pl_poly_plan)"
	@for c in $$($(POLY_BENCH_HOST) cases); do \
	  valgrind --tool=callgrind --toggle-collect=vigil_pl_poly_plan \
	    --callgrind-out-file=$(POLY_BENCH_DIR)/cg.$$c \
	    $(POLY_BENCH_HOST) one $$c >$(POLY_BENCH_DIR)/one.$$c 2>/dev/null || exit 1; \
	  tot=$$(awk '/^(summary|totals):/ { print $$2; exit }' $(POLY_BENCH_DIR)/cg.$$c); \
	  n=$$(awk '{ print $$2 }' $(POLY_BENCH_DIR)/one.$$c); \
	  echo "$$c $$((tot / (n > 0 ? n : 1)))" >>$(POLY_BENCH_DIR)/host.txt; \
	done
	@echo
	@echo "polygon planner (poly) against the baseline (tools/baselines/poly_baseline.c)"
	@echo "(T = L / 5 m/s + 3 s x turns; base Q = the core's L_opt / the baseline's L;"
	@echo " uncov% = share of the open area farther than c from the path, grid c/4, same for both;"
	@echo " beyond% = the uncovered share a flyable point within c could cover, the same test for both;"
	@echo " detrs, +T = the detours the baseline's completion added and their time, docs/design/plan.md;"
	@echo " $$(grep '^#' $(POLY_BENCH_DIR)/target.txt | sed 's/^# //'))"
	@$(POLY_BENCH_HOST) table $(POLY_BENCH_DIR)/host.txt $(POLY_BENCH_DIR)/target.txt \
	  $(POLY_VS_BASELINE)

# ---- the grid search ----------------------------------------------------------

GRID_LAYOUTS_SRC := tools/bench/grid_layouts.c host_sim/mapload.c
GRID_BENCH := $(BUILD)/rel/bench_grid
GRID_PGOPT := $(BUILD)/rel/pg_opt
GRID_CHECK := $(BUILD)/rel/grid_check
GRID_PROBE := $(BUILD)/rel/limits_probe
ALL_EXTRA += $(GRID_BENCH) $(GRID_PGOPT) $(GRID_CHECK)
$(eval $(call rel_tool,$(GRID_BENCH),tools/bench/bench_grid.c tools/bench/gridsim.c \
  tools/baselines/pgopt.c $(GRID_LAYOUTS_SRC)))
$(eval $(call rel_tool,$(GRID_PGOPT),tools/baselines/pg_opt.c tools/baselines/pgopt.c $(GRID_LAYOUTS_SRC)))
$(eval $(call rel_tool,$(GRID_CHECK),tools/bench/grid_check.c $(GRID_LAYOUTS_SRC)))
$(eval $(call rel_tool,$(GRID_PROBE),tools/bench/limits_probe.c))

# Instructions per decision on the emulated M4 (tools/bench/bench_grid_m4.c):
# the image with the default limits runs 32 x 32 maps; the same source in a
# build of its own with 64 x 64 limits runs 64 x 64 maps.
GRID_M4 := $(BUILD)/arm/bench_grid_m4.elf
GRID_M4_64_BUILD := $(BUILD)/grid64
GRID_M4_64 := $(GRID_M4_64_BUILD)/arm/bench_grid_m4.elf
GRID_M4_64C := $(GRID_COMPACT_BUILD)/arm/bench_grid_m4.elf
$(eval $(call arm_runner_elf,$(GRID_M4),$(BUILD)/arm/obj/tools/bench/bench_grid_m4.o))
EXTRA_PHONY += bench-grid-m4

bench-grid-m4: deps-target $(GRID_M4) ## instructions per grid decision on the M4, every chooser, 32x32 and 64x64 (full and compact layout)
	@$(MAKE) --no-print-directory -s BUILD=$(GRID_M4_64_BUILD) \
	  EXTRA_CFLAGS="-DVIGIL_GRID_MAX_W=64 -DVIGIL_GRID_MAX_H=64" $(GRID_M4_64)
	+@$(GRID_COMPACT_MAKE) $(GRID_M4_64C)
	@mkdir -p $(BUILD)/bench; rm -f $(BUILD)/bench/grid-m4.txt
	@echo "bench-grid: instructions per decision on the M4 (QEMU mps2-an386 $(ICOUNT)), 4 UAVs, D = 1"
	@for e in $(GRID_M4) $(GRID_M4_64) $(GRID_M4_64C); do \
	  timeout $(QEMU_TIMEOUT) $(QEMU_RUN) $(ICOUNT) -kernel $$e </dev/null \
	    >>$(BUILD)/bench/grid-m4.txt || { cat $(BUILD)/bench/grid-m4.txt; \
	    echo "bench-grid: M4 run of $$e failed"; exit 1; }; \
	done
	@grep -v '^# instructions per' $(BUILD)/bench/grid-m4.txt | grep -v 'grid-cost: done'
	@m=$$(awk '/^grid-cost: done/ { s += $$3 } END { print s + 0 }' $(BUILD)/bench/grid-m4.txt); \
	  if [ "$$m" -ne 0 ]; then echo "bench-grid: $$m M4 cost target(s) MISSED"; exit 1; fi; \
	  echo "bench-grid: M4 cost targets met"

# The radio table of the 64 x 64 maps of MAPS (bench_grid -R) needs the
# 64 x 64 limits on the host too: its own build, like the M4 one.
GRID_BENCH_64 := $(GRID_M4_64_BUILD)/rel/bench_grid

bench-grid: deps-host $(GRID_BENCH) ## Nattero et al. Tables I-II, maps (MAPS=<dir>), radio range (64x64 too), instructions per decision on the M4
	@st=0; $(GRID_BENCH) $(MAPS) || st=$$?; \
	  if [ -n "$(MAPS)" ]; then \
	    if $(MAKE) --no-print-directory -s BUILD=$(GRID_M4_64_BUILD) \
	      EXTRA_CFLAGS="-DVIGIL_GRID_MAX_W=64 -DVIGIL_GRID_MAX_H=64" $(GRID_BENCH_64); then \
	      r=0; $(GRID_BENCH_64) -R $(MAPS) || r=$$?; st=$$((st | r)); \
	    else st=$$((st | 1)); fi; \
	  fi; \
	  $(MAKE) --no-print-directory bench-grid-m4 || st=$$((st | 1)); exit $$st

grid-check: deps-host $(GRID_CHECK) $(GRID_PGOPT) ## check the M0-M3 layouts and the committed p_ij table
	$(GRID_CHECK) tests/fixtures/grids
	$(GRID_PGOPT) m1-6-6 grid_p_m1_6x6 | cmp - tests/fixtures/grids/m1-6-6.p.h && \
	  echo "tests/fixtures/grids/m1-6-6.p.h: matches tools/baselines/pg_opt output"

bench-grid-check: deps-host $(GRID_BENCH) $(GRID_PGOPT) ## bench-grid on broken maps: one message each, the rest run, non-zero exit
	@MAKE="$(MAKE)" BUILD=$(BUILD) tools/bench/check-bench-grid.sh

check-limits: deps-host ## rebuild with other limits (64x64, 255x255, out of range): no stale objects
	@MAKE="$(MAKE)" CHECK_BUILD=$(BUILD)/check-rebuild tools/scripts/check-rebuild.sh

# ---- the swarm harness ----------------------------------------------------------

BENCH_SIM := $(SIM_DIR)/bench-sim
$(eval $(call sim_prog,$(BENCH_SIM),$(SIM_DIR)/obj/apps/bench_sim.o,$(SIM_LIB),$(REL_LIB)))
ALL_EXTRA += $(BENCH_SIM)
# tests/sim/test_cli.sh checks its command line
test-sim: $(BENCH_SIM)

bench-sim: sim-build $(BENCH_SIM) ## swarm cost, N = 10 .. 65534 in-process: ns per UAV-tick, core share, memory, raw memq; fails on a missed target
	@$(BENCH_SIM)

bench-dist: sim-build deps-target $(UAV_ELF) ## urban6 in-process vs distributed (shards: 1 a UAV, 2, 1), windows on and off; swarm1000 over 2 and 4 shards; urban6 with 1, 3 and 6 emulated UAVs: wall time, us per tick, mean K, load, identical outputs
	@st=0; tools/bench/bench_dist.sh $(SIM_DIR) || st=1; echo; \
	tools/bench/bench_dist_swarm.sh $(SIM_DIR) || st=1; echo; \
	tools/bench/bench_dist_target.sh $(SIM_DIR) $(UAV_ELF) || st=1; exit $$st

RADIO_SEEDS ?= 5
radio-table: sim-build ## urban6 and grid12 under each radio model vs the disk (RADIO_SEEDS seeds)
	@tools/bench/radio-table.sh $(BUILD) $(RADIO_SEEDS)

# ---- the cover-time table on Moving AI maps (docs/grid-benchmark.md) ----------
#
# grid-table builds its program with 255 x 255 grid limits in its own build
# directory (the maps go up to 170 x 84 and 128 x 128) and runs every map of
# MAPS (default: the committed benchmark maps) with SEEDS seeds on JOBS
# processes; a call stops starting rows after BUDGET seconds, the next call
# continues. GRID_TABLE_ROW="MAP_FILE M D CHOOSER SEED" reruns one row.

GRID_TABLE_SRC := tools/bench/grid_table.c tools/bench/gtab.c tools/bench/gtab_table.c \
  tools/baselines/pgopt.c host_sim/mapload.c
GRID_TABLE := $(BUILD)/rel/grid_table
$(eval $(call rel_tool,$(GRID_TABLE),$(GRID_TABLE_SRC)))
GRID_TABLE_LIMITS := -DVIGIL_GRID_MAX_W=255 -DVIGIL_GRID_MAX_H=255
GRID_TABLE_BUILD := $(BUILD)/grid255
GRID_TABLE_BIG := $(GRID_TABLE_BUILD)/rel/grid_table
GRID_MAPS := tools/bench/maps
SEEDS ?= 20
JOBS ?= 2
BUDGET ?= 540
OUT ?= $(BUILD)/grid-table
GRID_TABLE_ROW ?=
EXTRA_PHONY += grid-table grid-table-tool grid-table-figure grid-table-row check-grid-table

grid-table-tool: deps-host
	@$(MAKE) --no-print-directory BUILD=$(GRID_TABLE_BUILD) EXTRA_CFLAGS="$(GRID_TABLE_LIMITS)" \
	  $(GRID_TABLE_BIG)

grid-table: grid-table-tool ## cover-time table: MAPS (default the committed maps) x M 1..16 x D 1,2 x choosers x SEEDS into OUT (resumable, BUDGET s a call)
	@$(GRID_TABLE_BIG) table -s $(SEEDS) -j $(JOBS) -b $(BUDGET) $(or $(MAPS),$(GRID_MAPS)) $(OUT)

grid-table-figure: deps-sim ## the table's figure from OUT: max l_i / LB against M, a panel per map, a line per chooser, D = 1 and 2 (FIG formats)
	@FIG='$(FIG)' tools/plot/plot_grid_table.sh $(OUT) 1
	@FIG='$(FIG)' tools/plot/plot_grid_table.sh $(OUT) 2

grid-table-row: grid-table-tool ## rerun one row of the table: GRID_TABLE_ROW="MAP_FILE M D CHOOSER SEED"
	@$(GRID_TABLE_BIG) row $(GRID_TABLE_ROW)

# make test runs it (tests.mk): the maps' checksums, resumability, the summary
check-grid-table: deps-host $(GRID_TABLE) ## short form of grid-table: map checksums, sliced / killed / resumed runs give the same CSV, summary arithmetic, LB
	@tools/bench/check-grid-table.sh $(GRID_TABLE)
test-host: check-grid-table

# ---- the two grid state layouts: the same moves ------------------------------
#
# grid-compact-check: tools/bench/grid_trace.c in the full and the compact
# layout (both 64 x 64 limits), NC, LRTA*, RW and PART, seeds 1 to
# GRID_TRACE_SEEDS, fails if a run differs where the compact layout's
# saturation of u cannot matter (grid.md, "Storage"). "maps": the 32 x 32
# and 64 x 64 maps of tools/bench/maps, M = 1, 4, 8, D = 1 and 2.
# "saturation": where it can matter, open 8 x 8 and 16 x 16, M = 1, 4,
# D = 100, 200, 255, reporting max l_i in both layouts.
GRID_TRACE_SRC := tools/bench/grid_trace.c tools/bench/gtab.c tools/baselines/pgopt.c host_sim/mapload.c
$(eval $(call rel_tool,$(BUILD)/rel/grid_trace,$(GRID_TRACE_SRC)))
GRID_TRACE_MAPS := $(sort $(wildcard tools/bench/maps/*-32-32*.map tools/bench/maps/*-64-64*.map))
GRID_TRACE_SEEDS ?= 10
EXTRA_PHONY += grid-compact-check

grid-compact-check: deps-host ## the compact grid layout makes the full layout's moves (NC, LRTA*, RW, PART; 32x32 and 64x64 maps; saturation)
	@$(MAKE) --no-print-directory -s BUILD=$(GRID_M4_64_BUILD) \
	  EXTRA_CFLAGS="-DVIGIL_GRID_MAX_W=64 -DVIGIL_GRID_MAX_H=64" $(GRID_M4_64_BUILD)/rel/grid_trace
	+@$(GRID_COMPACT_MAKE) $(GRID_COMPACT_BUILD)/rel/grid_trace
	@SEEDS=$(GRID_TRACE_SEEDS) TEAMS="1 4 8" DS="1 2" tools/bench/check-grid-compact.sh \
	  $(GRID_M4_64_BUILD)/rel/grid_trace $(GRID_COMPACT_BUILD)/rel/grid_trace $(BUILD)/bench maps \
	  $(GRID_TRACE_MAPS)
	@SEEDS=$(GRID_TRACE_SEEDS) TEAMS="1 4" DS="100 200 255" tools/bench/check-grid-compact.sh \
	  $(GRID_M4_64_BUILD)/rel/grid_trace $(GRID_COMPACT_BUILD)/rel/grid_trace $(BUILD)/bench \
	  saturation tools/bench/maps/empty-8-8.map tools/bench/maps/empty-16-16.map
