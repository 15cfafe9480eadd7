# Coverage planner (plan): benchmark and figures. Included by the Makefile.
#
#   make bench-plan    table of cells, turns, L, L_opt, Q, time cost, the
#                      area clearance leaves uncovered and instruction
#                      counts (host: callgrind; target: QEMU -icount) for
#                      the rectangle planner, then the polygon planner's
#                      tables beside its baseline (make bench-poly, hooked
#                      in by tools/mk/poly.mk); exit 1 when a target of
#                      either is missed
#   make plan-figure   out/plan/urban.png (merged) and urban_paper.png
#   make plan-plot PLAN_CASE=holes160 PLAN_METHOD=paper   any named case

PLAN_BENCH_HOST := $(BUILD)/rel/bench_plan
PLAN_BENCH_ARM  := $(BUILD)/arm/bench_plan.elf
PLAN_PLOT       := $(BUILD)/rel/plot_plan
PLAN_BENCH_DIR  := $(BUILD)/bench-plan
PLAN_OUT        ?= out/plan
PLAN_CASE       ?= urban6
PLAN_METHOD     ?= merged
PLAN_ICOUNT     ?= -icount shift=0,sleep=off

# Hook for more planner tables printed by the same `make bench-plan` (the
# polygon module's, say): BENCH_PLAN_EXTRA is one shell command line run
# after the rectangle table (recipes expand it late, so a fragment included
# after this one may set it); when it fails, bench-plan fails. Its tools go
# in as extra prerequisites from that fragment: `bench-plan: $(THEIR_TOOL)`.
BENCH_PLAN_EXTRA ?=

ALL_EXTRA   += $(PLAN_PLOT)
EXTRA_PHONY += bench-plan plan-figure plan-plot

# (the Makefile defines REL_LIB and friends after including this file, so
# prerequisites spell the paths out)
$(PLAN_BENCH_HOST): $(BUILD)/rel/obj/tools/bench_plan.o $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(PLAN_PLOT): $(BUILD)/rel/obj/tools/plot_plan.o $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(BUILD)/arm/obj/tools/bench_plan_arm.o: tools/bench_plan.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_TEST) -DBENCH_PLAN_TARGET $(INCLUDES) -Itests $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(PLAN_BENCH_ARM): $(BUILD)/arm/obj/tools/bench_plan_arm.o $(BUILD)/arm/libvigil.a \
    $(BUILD)/arm/startup.o \
    firmware/target/mps2.ld
	$(ARM_CC) $(ARM_LDFLAGS) $(filter %.o %.a,$^) -o $@ -lm

bench-plan: deps-all $(PLAN_BENCH_HOST) $(PLAN_BENCH_ARM) ## planner tables, rectangles then polygons (with the baseline): cells, turns, L, Q, time cost, instructions host/M4; fails on a missed target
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
	@$(if $(strip $(BENCH_PLAN_EXTRA)),( $(BENCH_PLAN_EXTRA) ) || touch $(PLAN_BENCH_DIR)/failed,:)
	@if [ -e $(PLAN_BENCH_DIR)/failed ]; then echo "bench-plan: FAILED"; exit 1; fi

plan-figure: deps-all $(PLAN_PLOT) ## render the urban block's plan to out/plan/urban.png (gnuplot)
	@mkdir -p $(PLAN_OUT)
	$(PLAN_PLOT) $(PLAN_OUT) urban urban6 merged
	$(PLAN_PLOT) $(PLAN_OUT) urban_paper urban6 paper
	cd $(PLAN_OUT) && gnuplot urban.gp && gnuplot urban_paper.gp
	@echo "plan-figure: $(PLAN_OUT)/urban.png $(PLAN_OUT)/urban_paper.png"

plan-plot: deps-all $(PLAN_PLOT) ## render PLAN_CASE with PLAN_METHOD to out/plan/<case>_<method>.png
	@mkdir -p $(PLAN_OUT)
	$(PLAN_PLOT) $(PLAN_OUT) $(PLAN_CASE)_$(PLAN_METHOD) $(PLAN_CASE) $(PLAN_METHOD)
	cd $(PLAN_OUT) && gnuplot $(PLAN_CASE)_$(PLAN_METHOD).gp
	@echo "plan-plot: $(PLAN_OUT)/$(PLAN_CASE)_$(PLAN_METHOD).png"
