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

bench-core: deps-all bench-wire $(BENCH_CORE_HOST) $(BENCH_CORE_ARM) ## instructions per call: division, fusion, agent step, frames (+/- MAC), host and target
	@mkdir -p $(BUILD)/bench
	@echo "host (x86-64, -O2 core, callgrind Ir per call):"
	@$(BENCH_CORE_HOST) list | while IFS='	' read -r op what; do \
	  out=$(BUILD)/bench/callgrind.core.$$op; \
	  n=$$(valgrind --tool=callgrind --callgrind-out-file=$$out \
	       --toggle-collect=op_$$op $(BENCH_CORE_HOST) $$op 2>/dev/null) || exit 1; \
	  ir=$$(awk '/^summary:/ { print $$2 }' $$out); \
	  awk -v op="$$op" -v ir="$$ir" -v n="$$n" -v what="$$what" \
	    'BEGIN { printf "host   %-15s %8.0f  %s\n", op, ir / n, what }'; \
	done
	@echo "target (Cortex-M4, -Os core, QEMU -icount, instructions per call):"
	@timeout $(QEMU_TIMEOUT) $(QEMU_RUN) -icount shift=0,sleep=off \
	  -kernel $(BENCH_CORE_ARM) </dev/null
	@$(MAKE) --no-print-directory size | grep -E 'patrol core|largest|^ +[0-9]+ +static' | head -6
