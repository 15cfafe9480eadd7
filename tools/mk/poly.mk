# Polygon coverage planner (poly): benchmark against the reference baseline
# and figures. Included by the Makefile.
#
#   make bench-poly    per polygon case: Q, time cost, cells, turns, spurs,
#                      instructions (host: callgrind; M4: QEMU -icount) and
#                      the baseline's Q, time cost, cells, turns beside them,
#                      then the same with the core unrepaired
#                      (cfg.no_repair); exits 1 when a target is missed.
#                      make bench-plan runs it after the rectangle table.
#   make poly-figure   out/plan/<case>.png: polygons, core and baseline paths
#
# POLY_VS_BASELINE: gate (default) fails on every missed target; report
# prints the misses against the baseline (issue 11's comparison) without
# failing on them, and still fails on the M4 budget and on the floor (Q
# and T no worse than recorded in tools/bench_poly.c). .ci/run uses report
# while that comparison is not met (README, "Polygon areas").

POLY_BENCH_HOST := $(BUILD)/rel/bench_poly
POLY_BENCH_ARM  := $(BUILD)/arm/bench_poly.elf
POLY_BENCH_DIR  := $(BUILD)/bench-poly
POLY_ICOUNT     ?= -icount shift=0,sleep=off
POLY_VS_BASELINE ?= gate

# the polygon tables are part of make bench-plan (its hook, tools/mk/plan.mk)
BENCH_PLAN_EXTRA = $(MAKE) --no-print-directory bench-poly
bench-plan: $(POLY_BENCH_HOST) $(POLY_BENCH_ARM)

ALL_EXTRA   += $(POLY_BENCH_HOST)
EXTRA_PHONY += bench-poly poly-figure

$(POLY_BENCH_HOST): $(BUILD)/rel/obj/tools/bench_poly.o $(BUILD)/rel/obj/tools/poly_baseline.o \
    $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(BUILD)/arm/obj/tools/bench_poly_arm.o: tools/bench_poly.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_TEST) -DBENCH_POLY_TARGET $(INCLUDES) -Itests $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(POLY_BENCH_ARM): $(BUILD)/arm/obj/tools/bench_poly_arm.o $(BUILD)/arm/libvigil.a \
    $(BUILD)/arm/startup.o firmware/target/mps2.ld
	$(ARM_CC) $(ARM_LDFLAGS) $(filter %.o %.a,$^) -o $@ -lm

bench-poly: deps-all $(POLY_BENCH_HOST) $(POLY_BENCH_ARM) ## polygon planner vs the Fields2Cover-style baseline: Q, time cost, cells, turns, instructions host/M4
	@mkdir -p $(POLY_BENCH_DIR); rm -f $(POLY_BENCH_DIR)/host.txt
	@echo "bench-poly: target counts (QEMU mps2-an386 $(POLY_ICOUNT))"
	@timeout $(QEMU_TIMEOUT) $(QEMU_RUN) $(POLY_ICOUNT) -kernel $(POLY_BENCH_ARM) \
	  </dev/null >$(POLY_BENCH_DIR)/target.txt || \
	  { echo "bench-poly: target run failed"; cat $(POLY_BENCH_DIR)/target.txt; exit 1; }
	@echo "bench-poly: host counts (callgrind, instructions inside vigil_poly_plan)"
	@for c in $$($(POLY_BENCH_HOST) cases); do \
	  valgrind --tool=callgrind --toggle-collect=vigil_poly_plan \
	    --callgrind-out-file=$(POLY_BENCH_DIR)/cg.$$c \
	    $(POLY_BENCH_HOST) one $$c >$(POLY_BENCH_DIR)/one.$$c 2>/dev/null || exit 1; \
	  tot=$$(awk '/^(summary|totals):/ { print $$2; exit }' $(POLY_BENCH_DIR)/cg.$$c); \
	  n=$$(awk '{ print $$2 }' $(POLY_BENCH_DIR)/one.$$c); \
	  echo "$$c $$((tot / (n > 0 ? n : 1)))" >>$(POLY_BENCH_DIR)/host.txt; \
	done
	@echo
	@echo "polygon planner (poly) against the baseline (tools/poly_baseline.c)"
	@echo "(T = L / 5 m/s + 3 s x turns; base Q = the core's L_opt / the baseline's L;"
	@echo " uncov% = share of the open area farther than c from the path, grid c/4, same for both;"
	@echo " $$(grep '^#' $(POLY_BENCH_DIR)/target.txt | sed 's/^# //'))"
	@$(POLY_BENCH_HOST) table $(POLY_BENCH_DIR)/host.txt $(POLY_BENCH_DIR)/target.txt \
	  $(POLY_VS_BASELINE)

poly-figure: deps-all $(POLY_BENCH_HOST) ## polygon plans (core beside baseline) to out/plan/<case>.png (gnuplot)
	@mkdir -p $(or $(PLAN_OUT),out/plan)
	@for c in cityblock lfield star urban6poly; do \
	  $(POLY_BENCH_HOST) plot $$c $(or $(PLAN_OUT),out/plan) || exit 1; \
	  (cd $(or $(PLAN_OUT),out/plan) && gnuplot $$c.gp) || exit 1; \
	  echo "poly-figure: $(or $(PLAN_OUT),out/plan)/$$c.png"; \
	done

# make plan-figure draws the polygon cases too
plan-figure: poly-figure

# ---- the planner's flash in linked images (make size) ----------------------
# firmware/target/plan_example.c linked with --gc-sections three ways: a
# rectangle-only image, a polygon-capable one and one with both planners.
# tools/size-report.sh sums the planner objects' input sections in each
# image's link map (VIGIL_PLAN_IMAGES names the maps).
PLAN_IMG_DIR := $(BUILD)/arm/plan-image
PLAN_IMAGES  := $(PLAN_IMG_DIR)/rect.elf $(PLAN_IMG_DIR)/poly.elf $(PLAN_IMG_DIR)/both.elf
$(PLAN_IMG_DIR)/rect.elf: PLAN_IMG_DEFS := -DPLAN_RECT=1 -DPLAN_POLY=0
$(PLAN_IMG_DIR)/poly.elf: PLAN_IMG_DEFS := -DPLAN_RECT=0 -DPLAN_POLY=1
$(PLAN_IMG_DIR)/both.elf: PLAN_IMG_DEFS := -DPLAN_RECT=1 -DPLAN_POLY=1
$(PLAN_IMAGES): $(PLAN_IMG_DIR)/%.elf: firmware/target/plan_example.c $(ARM_LIB) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -Os -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
	  $(PLAN_IMG_DEFS) $(INCLUDES) $(EXTRA_CFLAGS) --specs=nano.specs --specs=nosys.specs -nostartfiles \
	  -Tfirmware/target/mps2.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
	  -Wl,--entry=plan_reset -Wl,-Map=$(@:.elf=.map) $< $(ARM_LIB) -o $@ -lm

size: $(PLAN_IMAGES)
size: export VIGIL_PLAN_IMAGES := $(PLAN_IMAGES:.elf=.map)
