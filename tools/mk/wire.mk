# Fuzzing and the wire/info benchmark.
#
#   make fuzz [FUZZ_SECONDS=60]   every fuzzer for FUZZ_SECONDS each (libFuzzer,
#                                 clang, ASan+UBSan), each seeded by its own
#                                 standalone build, corpus in $(BUILD)/fuzz/<name>/:
#                                   wire   the frame and payload decoders (tests/fuzz_wire.c)
#                                   agent  the whole agent under hostile frame
#                                          sequences, invariants of firmware/SECURITY.md
#                                          (tests/fuzz_agent.c)
#                                 plus every target other fragments add to FUZZ_EXTRA
#   make fuzz-<name>              one of them
#   make fuzz-replay              re-run every corpus and crash without libFuzzer
#   make bench-wire               instruction counts: callgrind (host), QEMU -icount (target)

FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_FLAGS   := -g -O1 -fno-omit-frame-pointer $(INCLUDES) -ffp-contract=off
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZERS      := wire agent
FUZZ_HDRS    := $(wildcard include/vigil/*.h)

fuzz_wire_SRC   := tests/fuzz_wire.c $(patsubst %,firmware/%.c,wire info err)
fuzz_agent_SRC  := tests/fuzz_agent.c $(patsubst %,firmware/%.c,agent patrol info wire grid path rng err)
# Longest input worth trying: a full frame plus slack; an agent script of
# a few dozen operations.
VIGIL_FUZZ_MAXLEN ?= 300
fuzz_wire_MAXLEN  ?= $(VIGIL_FUZZ_MAXLEN)
fuzz_agent_MAXLEN ?= 256
# The agent fuzzer's time goes to frames' CRC and MAC loops; keeping them
# out of the comparison tracing triples its speed (coverage elsewhere is
# unchanged, and fuzz_wire covers them).
# -O2 (after FUZZ_FLAGS' -O1) halves the time per input again, sanitizers
# and tracing unchanged (tests/fuzz_agent.c says where the rest goes).
fuzz_agent_COV  := -fsanitize-coverage-ignorelist=$(FUZZ_DIR)/agent-ignore.txt -O2
fuzz_agent_DEPS := $(FUZZ_DIR)/agent-ignore.txt

$(FUZZ_DIR)/agent-ignore.txt:
	@mkdir -p $(@D)
	@printf 'fun:vigil_crc32c\nfun:vigil_siphash24\nfun:sipround\nfun:same_bytes\n' > $@

FUZZ_EXTRA ?=
EXTRA_PHONY += fuzz fuzz-replay bench-wire $(FUZZERS:%=fuzz-%)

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

# ---- bench-wire ---------------------------------------------------------------
# (The Makefile defines REL_LIB / ARM_LIB after including this file, so the
# prerequisites spell the paths out.)

BENCH_WIRE_HOST := $(BUILD)/rel/bench_wire
BENCH_WIRE_ARM  := $(BUILD)/arm/bench_wire.elf

$(BENCH_WIRE_HOST): $(BUILD)/rel/obj/tools/bench_wire.o $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(BENCH_WIRE_ARM): $(BUILD)/arm/obj/tools/bench_wire.o $(BUILD)/arm/libvigil.a \
    $(BUILD)/arm/startup.o firmware/target/mps2.ld
	$(ARM_CC) $(ARM_LDFLAGS) $(filter %.o %.a,$^) -o $@ -lm

bench-wire: deps-all $(BENCH_WIRE_HOST) $(BENCH_WIRE_ARM) ## instructions per call of fusion and frame encode/decode (callgrind, QEMU -icount)
	$(call bench_ops,$(BENCH_WIRE_HOST),$(BENCH_WIRE_ARM))
