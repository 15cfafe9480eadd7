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
