# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/fuzz.mk - one libFuzzer harness per parser (tests/fuzz/), each
# also built standalone to seed and replay its corpus (clang, ASan+UBSan).
#
#   make fuzz [FUZZ_SECONDS=60]   every fuzzer for FUZZ_SECONDS each, corpus
#                                 in $(BUILD)/fuzz/<name>/:
#                                   wire      the frame and payload decoders
#                                   agent     the whole agent under hostile frame
#                                             sequences, the invariants of
#                                             docs/security.md
#                                   mavlink   the MAVLink parser and codec: raw
#                                             bytes and scripted frame streams,
#                                             keyed and not, fed whole and in
#                                             chunks (tests/fuzz/fuzz_mavlink.c)
#                                   autopilot the autopilot module fed MAVLink
#                                             frames, bytes, ticks, setpoints
#                                             and texts (tests/fuzz/fuzz_autopilot.c)
#                                   scenario  the scenario parser, planner and
#                                             world start
#   make fuzz-<name>              one of them
#   make fuzz-replay              re-run every corpus and crash without libFuzzer
##@ Fuzzing

FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_FLAGS   := -g -O1 -fno-omit-frame-pointer $(INCLUDES) -ffp-contract=off
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZERS      := wire agent mavlink autopilot
FUZZ_HDRS    := $(wildcard include/vigil/*.h)

fuzz_wire_SRC   := tests/fuzz/fuzz_wire.c $(patsubst %,firmware/%.c,wire info err)
fuzz_agent_SRC  := tests/fuzz/fuzz_agent.c $(patsubst %,firmware/%.c,agent patrol info wire path rng err) $(sort $(wildcard firmware/grid*.c))
fuzz_mavlink_SRC := tests/fuzz/fuzz_mavlink.c $(sort $(wildcard firmware/mavlink*.c)) firmware/sha256.c firmware/err.c
fuzz_autopilot_SRC := tests/fuzz/fuzz_autopilot.c firmware/autopilot.c firmware/geo.c firmware/fmath.c $(sort $(wildcard firmware/mavlink*.c)) firmware/sha256.c firmware/err.c
# Longest input worth trying: a full frame plus slack; an agent script of
# a few dozen operations.
VIGIL_FUZZ_MAXLEN ?= 300
fuzz_wire_MAXLEN  ?= $(VIGIL_FUZZ_MAXLEN)
fuzz_agent_MAXLEN ?= 256
# a stream of a few frames (a script step is 3 bytes and a payload)
fuzz_mavlink_MAXLEN ?= 1200
fuzz_autopilot_MAXLEN ?= 4096
# The agent fuzzer's time goes to frames' CRC and MAC loops; keeping them
# out of the comparison tracing triples its speed (coverage elsewhere is
# unchanged, and fuzz_wire covers them).
# -O2 (after FUZZ_FLAGS' -O1) halves the time per input again, sanitizers
# and tracing unchanged (tests/fuzz/fuzz_agent.c says where the rest goes).
fuzz_agent_COV  := -fsanitize-coverage-ignorelist=$(FUZZ_DIR)/agent-ignore.txt -O2
fuzz_agent_DEPS := $(FUZZ_DIR)/agent-ignore.txt

$(FUZZ_DIR)/agent-ignore.txt:
	@mkdir -p $(@D)
	@printf 'fun:vigil_crc32c\nfun:vigil_siphash24\nfun:sipround\nfun:same_bytes\n' > $@

FUZZ_EXTRA ?=
EXTRA_PHONY += fuzz fuzz-replay $(FUZZERS:%=fuzz-%)

# $(call fuzz_rules,NAME): libFuzzer and standalone builds, and fuzz-NAME.
define fuzz_rules
$(FUZZ_DIR)/fuzz_$(1): $$(fuzz_$(1)_SRC) $(FUZZ_HDRS) $$(fuzz_$(1)_DEPS)
	@mkdir -p $$(@D)
	$$(FUZZ_CC) $$(FUZZ_FLAGS) -fsanitize=fuzzer $$(FUZZ_SAN) $$(fuzz_$(1)_COV) $$(fuzz_$(1)_SRC) -o $$@ -lm

$(FUZZ_DIR)/fuzz_$(1)_standalone: $$(fuzz_$(1)_SRC) $(FUZZ_HDRS)
	@mkdir -p $$(@D)
	$$(FUZZ_CC) $$(FUZZ_FLAGS) -DVIGIL_FUZZ_STANDALONE $$(FUZZ_SAN) $$(fuzz_$(1)_SRC) -o $$@ -lm

fuzz-$(1): deps-all $(FUZZ_DIR)/fuzz_$(1) $(FUZZ_DIR)/fuzz_$(1)_standalone
	@d=$(FUZZ_DIR)/$(1); rm -rf $$$$d/seeds && mkdir -p $$$$d/seeds $$$$d/corpus $$$$d/crashes && \
	  $(FUZZ_DIR)/fuzz_$(1)_standalone --seeds $$$$d/seeds && \
	  $(FUZZ_DIR)/fuzz_$(1)_standalone $$$$d/seeds/* && \
	  $(FUZZ_DIR)/fuzz_$(1) -max_total_time=$$(FUZZ_SECONDS) -print_final_stats=1 \
	    -max_len=$$(fuzz_$(1)_MAXLEN) -artifact_prefix=$$$$d/crashes/ \
	    $$$$d/corpus $$$$d/seeds > $$$$d/last.log 2>&1; \
	  grep -E '^(Done |stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)' $$$$d/last.log | sed 's/^/fuzz-$(1): /'; \
	  if grep -qE 'ERROR|SUMMARY: |deadly signal|invariant failed' $$$$d/last.log; then \
	    echo "fuzz-$(1): FAILED (see $$$$d/last.log and $$$$d/crashes/)"; exit 1; fi; \
	  echo "fuzz-$(1): no crash, no invariant violation in $$(FUZZ_SECONDS) s"
endef
$(foreach f,$(FUZZERS),$(eval $(call fuzz_rules,$(f))))

fuzz: $(FUZZERS:%=fuzz-%) $(FUZZ_EXTRA) ## every fuzzer (frames, whole agent, ...) for FUZZ_SECONDS each (libFuzzer, ASan+UBSan)

fuzz-replay: $(FUZZERS:%=$(FUZZ_DIR)/fuzz_%_standalone) ## re-run the fuzz corpora and crashes without libFuzzer
	@for f in $(FUZZERS); do \
	  files=$$(find $(FUZZ_DIR)/$$f/seeds $(FUZZ_DIR)/$$f/corpus $(FUZZ_DIR)/$$f/crashes -type f 2>/dev/null); \
	  $(FUZZ_DIR)/fuzz_$${f}_standalone $$files || exit 1; \
	done

# ---- fuzz-agent-long: the long whole-agent run ------------------------------
#   make fuzz-agent-long [FUZZ_RUNS=10500000]
# One process, a fixed number of inputs, the same harness and invariants
# as fuzz-agent, UBSan, edge coverage, but neither ASan nor libFuzzer's
# comparison tracing: a profile of the traced build showed 62 % of the
# time in the trace-cmp hooks of the core's per-cell and per-peer loops
# (grid merge, raise, neighbour search), spread over twenty functions.
# The harness builds every frame from fields and seals it itself, so few
# of its branches wait for a magic value; the traced runs of make fuzz,
# whose corpus this run starts from when it exists, find those. The core
# and the harness keep all state in fixed arrays that the short ASan runs
# of make fuzz watch.
# Corpus in $(FUZZ_DIR)/long/corpus (kept between runs), log in run.log.
FUZZ_RUNS ?= 10500000
FUZZ_LONG := $(FUZZ_DIR)/long
EXTRA_PHONY += fuzz-agent-long

$(FUZZ_LONG)/fuzz_agent: $(fuzz_agent_SRC) $(FUZZ_HDRS) $(fuzz_agent_DEPS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -fsanitize=fuzzer -fno-sanitize-coverage=trace-cmp \
	  -fsanitize=undefined -fno-sanitize-recover=all $(fuzz_agent_COV) $(fuzz_agent_SRC) -o $@ -lm

fuzz-agent-long: deps-all $(FUZZ_LONG)/fuzz_agent $(FUZZ_DIR)/fuzz_agent_standalone ## the long agent run: FUZZ_RUNS inputs (10.5 M), UBSan, one core
	@d=$(FUZZ_LONG); mkdir -p $$d/corpus $$d/crashes && \
	  $(FUZZ_DIR)/fuzz_agent_standalone --seeds $$d/corpus && \
	  if [ -d $(FUZZ_DIR)/agent/corpus ]; then cp -n $(FUZZ_DIR)/agent/corpus/* $$d/corpus/ 2>/dev/null; true; fi && \
	  start=$$(date +%s); \
	  $$d/fuzz_agent -runs=$(FUZZ_RUNS) -max_len=$(fuzz_agent_MAXLEN) -print_final_stats=1 \
	    -artifact_prefix=$$d/crashes/ $$d/corpus > $$d/run.log 2>&1; \
	  rc=$$?; end=$$(date +%s); \
	  grep -E '^(Done |stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)' $$d/run.log | sed 's/^/fuzz-agent-long: /'; \
	  if [ $$rc -ne 0 ] || grep -qE 'ERROR|SUMMARY: |deadly signal|invariant failed|runtime error' $$d/run.log; then \
	    echo "fuzz-agent-long: FAILED (see $$d/run.log and $$d/crashes/)"; exit 1; fi; \
	  echo "fuzz-agent-long: $(FUZZ_RUNS) inputs in $$((end - start)) s, no crash, no invariant violation"

# The scenario fuzzer: parser, planner and world init (+ 50 ticks) under
# libFuzzer with ASan, UBSan and float-cast-overflow. Seeds: the shipped
# scenarios and the test scenario files. `make fuzz` runs it through
# FUZZ_EXTRA; `make fuzz-scenario FUZZ_SECONDS=600` on its own.
FUZZ_SC_DIR  := $(BUILD)/fuzz-scenario
# the whole harness library (the emulated-UAV bridge included: it is never
# started here, but the world calls it) and the whole core
FUZZ_SC_SRC  := tests/fuzz/fuzz_scenario.c $(SIM_LIB_SRC) $(CORE_SRC)
FUZZ_SC_FLAGS := -std=gnu99 -g -O1 -fno-omit-frame-pointer -ffp-contract=off $(INCLUDES) \
  -Ihost_sim -Ifirmware/target/flight -I$(SIM_GEN) -fsanitize=address,undefined,float-cast-overflow \
  -fno-sanitize-recover=all
FUZZ_SC_MAXLEN ?= 4096
EXTRA_PHONY += fuzz-scenario fuzz-scenario-replay
FUZZ_EXTRA += fuzz-scenario

$(FUZZ_SC_DIR)/fuzz_scenario: $(FUZZ_SC_SRC) $(SIM_GEN)/.stamp $(wildcard host_sim/*.h include/vigil/*.h firmware/*/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_SC_FLAGS) -fsanitize=fuzzer $(FUZZ_SC_SRC) $(SIM_GEN_C) -o $@ -llcm -lm
$(FUZZ_SC_DIR)/fuzz_scenario_standalone: $(FUZZ_SC_SRC) $(SIM_GEN)/.stamp $(wildcard host_sim/*.h include/vigil/*.h firmware/*/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_SC_FLAGS) -DVIGIL_FUZZ_STANDALONE $(FUZZ_SC_SRC) $(SIM_GEN_C) -o $@ -llcm -lm

FUZZ_SC_SEEDS = $(wildcard host_sim/scenarios/*.ini tests/fixtures/sim/*.ini tests/fixtures/scenarios/*/*.ini)

fuzz-scenario: deps-all deps-sim $(FUZZ_SC_DIR)/fuzz_scenario $(FUZZ_SC_DIR)/fuzz_scenario_standalone ## fuzz the scenario parser, planner and world init for FUZZ_SECONDS
	@mkdir -p $(FUZZ_SC_DIR)/corpus $(FUZZ_SC_DIR)/crashes
	@rm -rf $(FUZZ_SC_DIR)/seeds && mkdir -p $(FUZZ_SC_DIR)/seeds && \
	  for f in $(FUZZ_SC_SEEDS); do cp "$$f" $(FUZZ_SC_DIR)/seeds/$$(echo "$$f" | tr / _); done
	@$(FUZZ_SC_DIR)/fuzz_scenario_standalone $(FUZZ_SC_DIR)/seeds/*
	$(FUZZ_SC_DIR)/fuzz_scenario -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 \
	  -max_len=$(FUZZ_SC_MAXLEN) -rss_limit_mb=4096 -artifact_prefix=$(FUZZ_SC_DIR)/crashes/ \
	  -dict=tests/fuzz/fuzz_scenario.dict $(FUZZ_SC_DIR)/corpus $(FUZZ_SC_DIR)/seeds 2>&1 | \
	  tee $(FUZZ_SC_DIR)/last.log | grep -E '^#[0-9]+ *(DONE|pulse)|stat::|ERROR|SUMMARY' ; \
	  if grep -qE 'ERROR|SUMMARY: |deadly signal|invariant failed' $(FUZZ_SC_DIR)/last.log; then \
	    echo "fuzz-scenario: FAILED (see $(FUZZ_SC_DIR)/last.log and $(FUZZ_SC_DIR)/crashes/)"; exit 1; fi; \
	  echo "fuzz-scenario: no crash in $(FUZZ_SECONDS) s"

fuzz-scenario-replay: $(FUZZ_SC_DIR)/fuzz_scenario_standalone ## re-run the scenario corpus and crashes without libFuzzer
	@$(FUZZ_SC_DIR)/fuzz_scenario_standalone $$(find $(FUZZ_SC_DIR)/seeds $(FUZZ_SC_DIR)/corpus $(FUZZ_SC_DIR)/crashes -type f 2>/dev/null)
