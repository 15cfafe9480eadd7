# tools/mk/target.mk - the flight image (firmware/target/uav_image.c) and
# the swarm with emulated UAVs (host_sim/qemu_bridge.c).
#
#   make firmware     also builds build/arm/uav.elf, the flight image
#   make sim-target   urban6 with all six UAVs on emulated Cortex-M4s

UAV_ELF := $(BUILD)/arm/uav.elf
UAV_CFLAGS := $(ARM_ARCH) -Os -std=c99 -pedantic -Wall -Wextra -Werror -Wconversion \
  -Wdouble-promotion -Wshadow -Wvla -Wstack-usage=1024 -fstack-usage -fcallgraph-info=su \
  -ffunction-sections -fdata-sections -fno-common -ffp-contract=off -fno-math-errno
$(BUILD)/arm/uav/uav_image.o: firmware/target/uav_image.c firmware/target/uav_proto.h \
    $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(UAV_CFLAGS) $(INCLUDES) -c $< -o $@
$(UAV_ELF): $(BUILD)/arm/uav/uav_image.o $(ARM_LIB) firmware/target/uav.ld
	$(ARM_CC) $(ARM_ARCH) --specs=nano.specs --specs=nosys.specs -nostartfiles \
	  -Tfirmware/target/uav.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
	  -Wl,--print-memory-usage $(BUILD)/arm/uav/uav_image.o $(ARM_LIB) -o $@ -lm

firmware: $(UAV_ELF)

# The bridge is part of the harness (world.c drives it).
$(SIM_DIR)/vigil-sim $(SIM_DIR)/vigil-node $(SIM_DIR)/bench-sim: $(SIM_DIR)/obj/qemu_bridge.o
$(SIM_DIR)/vigil-sim-asan: $(SIM_DIR)/asan/qemu_bridge.o
$(SIM_DIR)/obj/world.o $(SIM_DIR)/asan/world.o: host_sim/qemu_bridge.h
# (it calls the core's link framing: the library once more after it)
$(SIM_DIR)/vigil-sim $(SIM_DIR)/vigil-node $(SIM_DIR)/bench-sim: SIM_LIBS := $(SIM_CORE_LIB) $(SIM_LIBS)
$(SIM_DIR)/vigil-sim-asan: SIM_LIBS := $(BUILD)/host/libvigil.a $(SIM_LIBS)

# make test-sim: the framing's suite and the emulated-UAV tests too
# (tests/sim/test_target*.sh, picked up by its glob) need the image.
SIM_UNIT_TESTS += $(BUILD)/host/test_link
test-sim: deps-target $(UAV_ELF) $(BUILD)/host/test_link

EXTRA_PHONY += sim-target size-image

sim-target: sim-build deps-target $(UAV_ELF) ## urban6 with all six UAVs on emulated Cortex-M4s (the flight image on QEMU), cmp against the host run
	@$(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out out/host --quiet
	@$(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out out/target --target all \
	  --target-image $(UAV_ELF) --quiet
	@n=$(basename $(notdir $(SIM_SCENARIO))); fail=0; \
	for f in tracks.csv timeseries.csv idleness.csv summary.txt results.txt info.csv \
	    tracks_noncoop.csv vigil.lcmlog; do \
	  if cmp -s out/host/$$n/$$f out/target/$$n/$$f; then echo "  $$f: byte-identical"; \
	  else echo "  $$f: DIFFERS"; fail=1; fi; \
	done; \
	sed 's/^/  /' out/target/$$n/wallclock.txt; \
	awk '/^\[uav/ { u = $$2; sub(/\]/, "", u) } /^instr_per_tick_mean/ { m[u] = $$3 } /^instr_per_tick_max/ { x[u] = $$3 } \
	  /^stack_used/ { s[u] = $$3 } END { for (k in m) printf "  UAV %s instructions per tick: mean %s, worst %s; stack %s B\n", k, m[k], x[k], s[k] }' \
	  out/target/$$n/target.txt | sort; \
	echo "  per-UAV counters: out/target/$$n/target.txt"; exit $$fail

size-image: deps-target $(UAV_ELF) ## the flight image: sections, memory map, static stack bound
	@echo "== $(UAV_ELF): sections (bytes)"
	@$(ARM_SIZE) -A $(UAV_ELF) | awk '$$1 ~ /^\.(vectors|text|ARM\.exidx|data|bss|noinit)$$/ { printf "  %-10s %7d  at 0x%08x\n", $$1, $$2, $$3 }'
	@lo=$$($(ARM_NM) $(UAV_ELF) | awk '$$3 == "__StackLimit" { print $$1 }'); \
	hi=$$($(ARM_NM) $(UAV_ELF) | awk '$$3 == "__stack" { print $$1 }'); \
	printf '  %-10s %7d  at 0x%s (grows down from 0x%s)\n' stack $$((0x$$hi - 0x$$lo)) $$lo $$hi; \
	printf '  %-10s %7d  at 0x%s (PSRAM: the boot count, kept across resets)\n' persist 12 \
	  $$($(ARM_NM) $(UAV_ELF) | awk '$$3 == "uav_persist" { print $$1 }')
	@$(ARM_SIZE) -B $(UAV_ELF) | awk 'NR == 2 { printf "  flash %d B (.text + .data), RAM %d B (.data + .bss) + stack\n", $$1 + $$2, $$2 + $$3 }'
	@echo "== static stack bound of the image (frames + deepest callee chain; libc/libm frames count 0)"
	@awk -v entry=uav_reset -f tools/stack-depth.awk $(BUILD)/arm/core/*.ci $(BUILD)/arm/uav/uav_image.ci

# make size also reports the flight image (its static stack bound is what
# the painted high-water mark in target.txt is held against).
size: size-image
