# tools/mk/sim.mk - the swarm harness (host_sim/): vigil-sim, vigil-node,
# bench-sim, the LCM types and the harness tests.
#
#   make sim          run host_sim/scenarios/urban6.ini (+ baseline), figures in out/urban6/
#   make test-sim     every harness test (units, determinism, faults, udpm, log replay)
#   make bench-sim    cost table, N = 10 .. 65534 UAVs; exit 1 on a missed target
#   make sim-netns2   two hosts (ip netns + veth), frames crossing between them

SIM_DIR   := $(BUILD)/sim
SIM_GEN   := $(BUILD)/lcmgen
SIM_TYPES := $(sort $(wildcard host_sim/lcmtypes/*.lcm))
SIM_GEN_C := $(patsubst host_sim/lcmtypes/%.lcm,$(SIM_GEN)/%.c,$(SIM_TYPES))
SIM_GEN_O := $(SIM_GEN_C:$(SIM_GEN)/%.c=$(SIM_DIR)/gen/%.o)
SIM_CORE  := scenario radio metrics sim_agent world output mapload
SIM_OBJ   := $(SIM_CORE:%=$(SIM_DIR)/obj/%.o)
# -- world: the tampering medium (tamper.c), called by world.c at delivery
SIM_CORE  += tamper
SIM_OBJ   += $(SIM_DIR)/obj/tamper.o
EXTRA_PHONY += bench-dist
bench-dist: sim-build ## urban6 in-process vs distributed (vigil-node processes over udpm): wall time, identical outputs
	@host_sim/bench_dist.sh $(SIM_DIR)
# -- end world
SIM_CFLAGS := $(TEST_WARN) -O2 -g $(INCLUDES) -Ihost_sim -I$(SIM_GEN) $(EXTRA_CFLAGS)
# lcm-gen's C does not pass the strict flags; it gets its own.
SIM_GEN_CFLAGS := -std=gnu99 -O2 -g -Wall -Wno-pedantic -Wno-unused-parameter -I$(SIM_GEN)
SIM_LIBS  := -llcm -lm
# The Makefile defines REL_LIB after including this file: spell it out.
SIM_CORE_LIB := $(BUILD)/rel/libvigil.a
SIM_UNIT_TESTS := $(BUILD)/host/test_sim_scenario $(BUILD)/host/test_sim_radio \
  $(BUILD)/host/test_sim_metrics
SIM_BINS  := $(SIM_DIR)/vigil-sim $(SIM_DIR)/vigil-node $(SIM_DIR)/bench-sim \
  $(SIM_DIR)/vigil-logcheck
SIM_SCENARIO ?= host_sim/scenarios/urban6.ini

test_sim_scenario_EXTRA := host_sim/scenario.c host_sim/sim_agent.c tools/mapload.c
test_sim_scenario_HOSTONLY := 1
test_sim_radio_EXTRA := host_sim/radio.c
test_sim_radio_HOSTONLY := 1
test_sim_metrics_EXTRA := host_sim/metrics.c
test_sim_metrics_HOSTONLY := 1

EXTRA_PHONY += sim sim-build test-sim bench-sim sim-netns2 deps-sim

deps-sim:
	@$(BOOTSTRAP) sim

$(SIM_GEN)/.stamp: $(SIM_TYPES) | deps-sim
	@rm -rf $(SIM_GEN) && mkdir -p $(SIM_GEN)
	lcm-gen -c --c-cpath $(SIM_GEN) --c-hpath $(SIM_GEN) $(SIM_TYPES)
	@touch $@

$(SIM_GEN_C): $(SIM_GEN)/.stamp
	@:

$(SIM_DIR)/gen/%.o: $(SIM_GEN)/%.c
	@mkdir -p $(@D)
	$(CC) $(SIM_GEN_CFLAGS) -c $< -o $@

$(SIM_DIR)/obj/%.o: host_sim/%.c $(SIM_GEN)/.stamp
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) -MMD -MP -c $< -o $@

$(SIM_DIR)/vigil-sim: $(SIM_DIR)/obj/vigil_sim.o $(SIM_OBJ) $(SIM_GEN_O) $(SIM_CORE_LIB)
	$(CC) $^ -o $@ $(SIM_LIBS)
$(SIM_DIR)/vigil-node: $(SIM_DIR)/obj/vigil_node.o $(SIM_OBJ) $(SIM_GEN_O) $(SIM_CORE_LIB)
	$(CC) $^ -o $@ $(SIM_LIBS)
$(SIM_DIR)/bench-sim: $(SIM_DIR)/obj/bench_sim.o $(SIM_OBJ) $(SIM_GEN_O) $(SIM_CORE_LIB)
	$(CC) $^ -o $@ $(SIM_LIBS)
$(SIM_DIR)/vigil-logcheck: $(SIM_DIR)/obj/vigil_logcheck.o $(SIM_GEN_O)
	$(CC) $^ -o $@ $(SIM_LIBS)

# The same harness with ASan + UBSan over the sanitized core, for test-sim.
SIM_ASAN_OBJ := $(patsubst %,$(SIM_DIR)/asan/%.o,$(SIM_CORE) vigil_sim)
$(SIM_DIR)/asan/%.o: host_sim/%.c $(SIM_GEN)/.stamp
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) $(HOST_DBG) -MMD -MP -c $< -o $@
$(SIM_DIR)/vigil-sim-asan: $(SIM_ASAN_OBJ) $(SIM_GEN_O) $(BUILD)/host/libvigil.a
	$(CC) $(HOST_DBG) $^ -o $@ $(SIM_LIBS)

sim-build: deps-sim $(SIM_BINS)

sim: sim-build ## run the urban 6-UAV scenario (+ non-cooperative baseline): summary and figures in out/
	@$(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out out
	@tools/plot_sim.sh out/$(basename $(notdir $(SIM_SCENARIO)))

test-sim: sim-build deps-host $(SIM_UNIT_TESTS) $(SIM_DIR)/vigil-sim-asan ## harness tests: units, determinism, faults, scenario errors, udpm in a namespace, log replay
	@fail=0; for t in $(SIM_UNIT_TESTS); do \
	  echo "== $$t"; $$t || fail=1; done; \
	for t in tests/sim/test_*.sh; do \
	  echo "== $$t"; BUILD=$(BUILD) sh $$t || fail=1; done; \
	if [ $$fail -ne 0 ]; then echo "harness tests: FAILED"; exit 1; fi; \
	echo "harness tests: all passed"

# ---- bench-sim: same window for every N, core / harness split, targets ----
bench-sim: sim-build ## swarm cost, N = 10 .. 65534 in-process: ns per UAV-tick, core share, memory, raw memq; fails on a missed target
	@$(SIM_DIR)/bench-sim

sim-netns2: sim-build ## two emulated hosts (ip netns + veth): 3 vigil-nodes on each, frames cross the veth
	@host_sim/netns2.sh $(SIM_DIR) host_sim/scenarios/perimeter6.ini out/netns2

# ---- scenario parser: the shared Moving AI loader, the scenario fuzzer ----
# tools/mapload.c is the one .map loader of tools/ and host_sim/.
$(SIM_DIR)/obj/%.o: tools/%.c
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) -MMD -MP -c $< -o $@
$(SIM_DIR)/asan/%.o: tools/%.c
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) $(HOST_DBG) -MMD -MP -c $< -o $@

# The scenario fuzzer: parser, planner and world init (+ 50 ticks) under
# libFuzzer with ASan, UBSan and float-cast-overflow. Seeds: the shipped
# scenarios and the test scenario files. `make fuzz` runs it through
# FUZZ_EXTRA; `make fuzz-scenario FUZZ_SECONDS=600` on its own.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_SC_DIR  := $(BUILD)/fuzz-scenario
# every module world.c links with (the emulated-UAV bridge included: it is
# never started here, but world.c calls it)
FUZZ_SC_SRC  := tests/fuzz_scenario.c $(addprefix host_sim/,scenario.c radio.c metrics.c \
  sim_agent.c world.c tamper.c qemu_bridge.c) tools/mapload.c $(sort $(wildcard firmware/*.c))
FUZZ_SC_FLAGS := -std=gnu99 -g -O1 -fno-omit-frame-pointer -ffp-contract=off $(INCLUDES) \
  -Ihost_sim -I$(SIM_GEN) -fsanitize=address,undefined,float-cast-overflow \
  -fno-sanitize-recover=all
FUZZ_SC_MAXLEN ?= 4096
EXTRA_PHONY += fuzz-scenario fuzz-scenario-replay
FUZZ_EXTRA += fuzz-scenario

$(FUZZ_SC_DIR)/fuzz_scenario: $(FUZZ_SC_SRC) $(SIM_GEN)/.stamp $(wildcard host_sim/*.h include/vigil/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_SC_FLAGS) -fsanitize=fuzzer $(FUZZ_SC_SRC) $(SIM_GEN_C) -o $@ -llcm -lm
$(FUZZ_SC_DIR)/fuzz_scenario_standalone: $(FUZZ_SC_SRC) $(SIM_GEN)/.stamp $(wildcard host_sim/*.h include/vigil/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_SC_FLAGS) -DVIGIL_FUZZ_STANDALONE $(FUZZ_SC_SRC) $(SIM_GEN_C) -o $@ -llcm -lm

FUZZ_SC_SEEDS = $(wildcard host_sim/scenarios/*.ini tests/sim/*.ini tests/scenarios/*/*.ini)

fuzz-scenario: deps-all deps-sim $(FUZZ_SC_DIR)/fuzz_scenario $(FUZZ_SC_DIR)/fuzz_scenario_standalone ## fuzz the scenario parser, planner and world init for FUZZ_SECONDS
	@mkdir -p $(FUZZ_SC_DIR)/corpus $(FUZZ_SC_DIR)/crashes
	@rm -rf $(FUZZ_SC_DIR)/seeds && mkdir -p $(FUZZ_SC_DIR)/seeds && \
	  for f in $(FUZZ_SC_SEEDS); do cp "$$f" $(FUZZ_SC_DIR)/seeds/$$(echo "$$f" | tr / _); done
	@$(FUZZ_SC_DIR)/fuzz_scenario_standalone $(FUZZ_SC_DIR)/seeds/*
	$(FUZZ_SC_DIR)/fuzz_scenario -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 \
	  -max_len=$(FUZZ_SC_MAXLEN) -rss_limit_mb=4096 -artifact_prefix=$(FUZZ_SC_DIR)/crashes/ \
	  -dict=tests/fuzz_scenario.dict $(FUZZ_SC_DIR)/corpus $(FUZZ_SC_DIR)/seeds 2>&1 | \
	  tee $(FUZZ_SC_DIR)/last.log | grep -E '^#[0-9]+ *(DONE|pulse)|stat::|ERROR|SUMMARY' ; \
	  if grep -qE 'ERROR|SUMMARY: |deadly signal|invariant failed' $(FUZZ_SC_DIR)/last.log; then \
	    echo "fuzz-scenario: FAILED (see $(FUZZ_SC_DIR)/last.log and $(FUZZ_SC_DIR)/crashes/)"; exit 1; fi; \
	  echo "fuzz-scenario: no crash in $(FUZZ_SECONDS) s"

fuzz-scenario-replay: $(FUZZ_SC_DIR)/fuzz_scenario_standalone ## re-run the scenario corpus and crashes without libFuzzer
	@$(FUZZ_SC_DIR)/fuzz_scenario_standalone $$(find $(FUZZ_SC_DIR)/seeds $(FUZZ_SC_DIR)/corpus $(FUZZ_SC_DIR)/crashes -type f 2>/dev/null)
