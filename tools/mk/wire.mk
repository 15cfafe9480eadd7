# wire + info: the frame-decoder fuzz target and the wire/info benchmark.
#
#   make fuzz [FUZZ_SECONDS=60]   libFuzzer (clang, ASan+UBSan) on tests/fuzz_wire.c,
#                                 seeded with the golden frames, corpus in $(BUILD)/fuzz/
#   make bench-wire               instruction counts: callgrind (host), QEMU -icount (target)

FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_SRC     := tests/fuzz_wire.c firmware/wire.c firmware/info.c firmware/err.c
FUZZ_FLAGS   := -g -O1 -fno-omit-frame-pointer $(INCLUDES) -ffp-contract=off
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all

EXTRA_PHONY += fuzz fuzz-replay bench-wire

$(FUZZ_DIR)/fuzz_wire: $(FUZZ_SRC) include/vigil/wire.h include/vigil/info.h include/vigil/config.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -fsanitize=fuzzer $(FUZZ_SAN) $(FUZZ_SRC) -o $@ -lm

$(FUZZ_DIR)/fuzz_wire_standalone: $(FUZZ_SRC) include/vigil/wire.h include/vigil/info.h include/vigil/config.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -DVIGIL_FUZZ_STANDALONE $(FUZZ_SAN) $(FUZZ_SRC) -o $@ -lm

fuzz: deps-all $(FUZZ_DIR)/fuzz_wire $(FUZZ_DIR)/fuzz_wire_standalone ## fuzz the frame decoders for FUZZ_SECONDS (libFuzzer, ASan+UBSan)
	@rm -rf $(FUZZ_DIR)/seeds && mkdir -p $(FUZZ_DIR)/seeds $(FUZZ_DIR)/corpus $(FUZZ_DIR)/crashes
	@$(FUZZ_DIR)/fuzz_wire_standalone --seeds $(FUZZ_DIR)/seeds
	@$(FUZZ_DIR)/fuzz_wire_standalone $(FUZZ_DIR)/seeds/*
	$(FUZZ_DIR)/fuzz_wire -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 \
	  -max_len=$(VIGIL_FUZZ_MAXLEN) -artifact_prefix=$(FUZZ_DIR)/crashes/ \
	  $(FUZZ_DIR)/corpus $(FUZZ_DIR)/seeds 2>&1 | tee $(FUZZ_DIR)/last.log | \
	  grep -E '^(Done |stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)'; \
	  if grep -qE 'ERROR|SUMMARY: |deadly signal|invariant failed' $(FUZZ_DIR)/last.log; then \
	    echo "fuzz: FAILED (see $(FUZZ_DIR)/last.log and $(FUZZ_DIR)/crashes/)"; exit 1; fi; \
	  echo "fuzz: no crash in $(FUZZ_SECONDS) s"

fuzz-replay: $(FUZZ_DIR)/fuzz_wire_standalone ## re-run the fuzz corpus and crashes without libFuzzer
	@$(FUZZ_DIR)/fuzz_wire_standalone $$(find $(FUZZ_DIR)/seeds $(FUZZ_DIR)/corpus $(FUZZ_DIR)/crashes -type f 2>/dev/null)

# Longest input worth trying: a full frame plus slack.
VIGIL_FUZZ_MAXLEN ?= 300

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
