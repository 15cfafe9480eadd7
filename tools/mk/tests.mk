# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/tests.mk - the CMocka suites on the host (ASan + UBSan, -Werror)
# and the checks on the sources themselves: make test (which also runs
# check-baseline, tools/mk/bench.mk).
#
# test_<suite>_EXTRA: extra sources (host and target) a suite links with.
# test_<suite>_HOSTONLY = 1: the suite does not run on the target.
##@ Tests

test_grid_map_EXTRA := host_sim/mapload.c tools/bench/grid_layouts.c tools/baselines/pgopt.c
SIM_SCENARIO_SRC := $(sort $(wildcard host_sim/scenario*.c)) host_sim/sim_agent.c host_sim/mapload.c \
  host_sim/autopilot_model.c
test_sim_scenario_EXTRA := $(SIM_SCENARIO_SRC)
test_sim_scenario_HOSTONLY := 1
test_sim_radio_EXTRA := $(sort $(wildcard host_sim/radio*.c))
test_sim_radio_HOSTONLY := 1
test_sim_counters_EXTRA := $(test_sim_radio_EXTRA)
test_sim_counters_HOSTONLY := 1
test_sim_metrics_EXTRA := host_sim/metrics.c
test_sim_metrics_HOSTONLY := 1
test_sim_control_EXTRA := host_sim/control.c host_sim/siphash.c
test_sim_control_HOSTONLY := 1
test_sim_apm_EXTRA := host_sim/autopilot_model.c
test_sim_apm_HOSTONLY := 1

HOST_TESTS := $(SUITES:%=$(BUILD)/host/test_%)
EXTRA_PHONY += test test-host check-core check-spdx check-cycles check-links check-plan-geom

# The grid suites of the layouts, the partition chooser and the agent's
# grid mission also run in a build of their own with 64 x 64 limits in the
# compact layout (VIGIL_GRID_COMPACT), host and M4.
GRID_COMPACT_BUILD := $(BUILD)/grid64c
GRID_COMPACT_FLAGS := -DVIGIL_GRID_MAX_W=64 -DVIGIL_GRID_MAX_H=64 -DVIGIL_GRID_COMPACT=1
GRID_COMPACT_SUITES := grid_compact grid_part agent_grid
GRID_COMPACT_MAKE = $(MAKE) --no-print-directory -s BUILD=$(GRID_COMPACT_BUILD) \
  EXTRA_CFLAGS="$(GRID_COMPACT_FLAGS)" SUITES="$(GRID_COMPACT_SUITES)"
GRID_COMPACT_HOST := $(GRID_COMPACT_SUITES:%=$(GRID_COMPACT_BUILD)/host/test_%)

test: test-host ## every CMocka suite on the host (ASan+UBSan, -Werror) and the source checks

test-host: deps-host check-core check-spdx check-cycles check-links check-plan-geom check-baseline $(HOST_TESTS)
	+@$(GRID_COMPACT_MAKE) $(GRID_COMPACT_HOST)
	@fail=0; for t in $(HOST_TESTS) $(GRID_COMPACT_HOST); do \
	  echo "== $$t"; $$t || fail=1; \
	done; \
	if [ $$fail -ne 0 ]; then echo "host tests: FAILED"; exit 1; fi; \
	echo "host tests: all $(words $(HOST_TESTS) $(GRID_COMPACT_HOST)) suites passed"

check-core: ## the core's sources: libc only, no heap, no stdio, no double
	@tools/scripts/check-core.sh

check-spdx: ## every tracked source carries its SPDX licence line
	@tools/scripts/check-spdx.sh

check-links: ## every relative link in the Markdown documents names a file of the tree
	@tools/scripts/check-links.sh

check-cycles: $(HOST_OBJ) ## no two files of the core call into each other (make test-sim checks the harness)
	@tools/scripts/check-cycles.sh core $(HOST_OBJ)

PLAN_HOST_OBJ = $(filter $(BUILD)/host/core/plan/%,$(HOST_OBJ))
check-plan-geom: $(PLAN_HOST_OBJ) ## each geometry primitive of the planners is defined once, in plan_geom.c (nm and debug info)
	@tools/scripts/check-plan-geom.sh $(PLAN_HOST_OBJ)

# Host objects of tests, tools and their extra sources.
$(BUILD)/host/obj/%.o: %.c | deps-host
	@mkdir -p $(@D)
	$(CC) $(TEST_WARN) $(HOST_DBG) $(TOOL_INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/rel/obj/%.o: %.c | deps-host
	@mkdir -p $(@D)
	$(CC) $(TEST_WARN) $(HOST_REL) $(TOOL_INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

define host_test_rule
$(BUILD)/host/test_$(1): $(patsubst %.c,$(BUILD)/host/obj/%.o,$(call suite_src,$(1)) $(test_$(1)_EXTRA)) $(HOST_LIB)
	$$(CC) $(HOST_DBG) $$^ -o $$@ -lcmocka -lm
endef
$(foreach s,$(SUITES),$(eval $(call host_test_rule,$(s))))

# A host tool that links only the release core: $(call rel_tool,BIN,SOURCES).
define rel_tool
$(1): $(patsubst %.c,$(BUILD)/rel/obj/%.o,$(2)) $(REL_LIB)
	$$(CC) $(HOST_REL) $$^ -o $$@ -lm
endef

# test_plan_bits compares the planner's bits on the host and the M4 with
# hashes the host's release build writes at build time (never committed).
PLAN_BITS_GEN := $(BUILD)/rel/plan_bits_gen
PLAN_BITS_H   := $(BUILD)/gen/plan_bits_expect.h
PLAN_BITS_OBJ := $(BUILD)/host/obj/tests/core/test_plan_bits.o \
  $(BUILD)/arm/obj/tests/core/test_plan_bits.o
$(eval $(call rel_tool,$(PLAN_BITS_GEN),tests/support/plan_bits_gen.c))
$(PLAN_BITS_H): $(PLAN_BITS_GEN)
	@mkdir -p $(@D)
	$(PLAN_BITS_GEN) >$@.tmp && mv $@.tmp $@
$(PLAN_BITS_OBJ): $(PLAN_BITS_H)
$(PLAN_BITS_OBJ): TOOL_INCLUDES += -I$(BUILD)/gen

# The GIF checker that test-sim runs on swarm.gif (tests/support/gifcheck.c).
GIFCHECK := $(BUILD)/rel/gifcheck
ALL_EXTRA += $(GIFCHECK)
$(GIFCHECK): $(BUILD)/rel/obj/tests/support/gifcheck.o
	$(CC) $(HOST_REL) $^ -o $@
