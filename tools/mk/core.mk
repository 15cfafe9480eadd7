# Patrol core benchmark: make bench-core = bench-wire (frames, fusion) plus
# the ops in tools/bench_core.c (division, contact, agent step/rx/tx).

BENCH_CORE_HOST := $(BUILD)/rel/bench_core
BENCH_CORE_ARM  := $(BUILD)/arm/bench_core.elf
EXTRA_PHONY += bench-core

$(BENCH_CORE_HOST): $(BUILD)/rel/obj/tools/bench_core.o $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(BENCH_CORE_ARM): $(BUILD)/arm/obj/tools/bench_core.o $(BUILD)/arm/libvigil.a \
    $(BUILD)/arm/startup.o firmware/target/mps2.ld
	$(ARM_CC) $(ARM_LDFLAGS) $(filter %.o %.a,$^) -o $@ -lm

# $(call bench_ops,HOST_BIN,TARGET_ELF): instructions per call of every op
# a tools/bench_main.h benchmark lists; host by callgrind (collecting only
# inside op_<name>), target by the benchmark itself under QEMU -icount.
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
	@timeout $(QEMU_TIMEOUT) $(QEMU_RUN) -icount shift=0,sleep=off -kernel $(2) </dev/null | \
	  grep -v '^frames:'
endef

bench-core: deps-all bench-wire $(BENCH_CORE_HOST) $(BENCH_CORE_ARM) ## instructions per call: division, fusion, agent step, frames (+/- MAC), host and target
	$(call bench_ops,$(BENCH_CORE_HOST),$(BENCH_CORE_ARM))
	@$(MAKE) --no-print-directory size | grep -E 'patrol core|largest|^ +[0-9]+ +static' | head -6

# A planner case drawn in text (README, terminals): make plan-ascii PLAN_CASE=urban6
PLAN_ASCII := $(BUILD)/rel/plan_ascii
ALL_EXTRA += $(PLAN_ASCII)
EXTRA_PHONY += plan-ascii
$(PLAN_ASCII): $(BUILD)/rel/obj/tools/plan_ascii.o $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm
plan-ascii: deps-host $(PLAN_ASCII) ## draw PLAN_CASE (default urban6) with PLAN_METHOD in text
	@$(PLAN_ASCII) $(or $(PLAN_CASE),urban6) $(or $(PLAN_METHOD),merged)
