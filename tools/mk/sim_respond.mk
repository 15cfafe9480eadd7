# tools/mk/sim_respond.mk - responding to events (issue 13): the harness
# module host_sim/respond.c, linked wherever world.c is, and the responder's
# cost in `make size` (the patrol core with VIGIL_AGENT_RESPOND=1 next to
# the patrol-only line, which is built with VIGIL_AGENT_RESPOND=0).

$(SIM_DIR)/vigil-sim $(SIM_DIR)/vigil-node $(SIM_DIR)/bench-sim: $(SIM_DIR)/obj/respond.o
$(SIM_DIR)/vigil-sim-asan: $(SIM_DIR)/asan/respond.o
$(SIM_DIR)/obj/world.o $(SIM_DIR)/asan/world.o $(SIM_DIR)/obj/output.o: host_sim/respond.h
FUZZ_SC_SRC += host_sim/respond.c

# ---- make size: what responding adds to the patrol core ----
# The patrol-only line of `make size` is built with VIGIL_AGENT_RESPOND=0
# (the Makefile's patrol-only rules); this builds the same agent with the
# responder (VIGIL_AGENT_RESPOND=1) and the same flight image around it
# (firmware/target/flight_example.c then configures a responder and calls
# its entry point), and sums the core's symbols in both images.
RESPOND_AGENT := $(BUILD)/arm/patrol-respond/agent.o
RESPOND_ELF   := $(BUILD)/arm/flight-example-respond.elf
$(RESPOND_AGENT): firmware/agent.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CORE) $(ARM_TUNE) $(INCLUDES) $(EXTRA_CFLAGS) -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=1 -MMD -MP -c $< -o $@
$(RESPOND_ELF): firmware/target/flight_example.c $(RESPOND_AGENT) $(patsubst %,$(BUILD)/arm/core/%.o,patrol info wire path rng err) | deps-target
	$(ARM_CC) $(ARM_ARCH) -Os -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
	  -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=1 $(INCLUDES) $(EXTRA_CFLAGS) --specs=nano.specs --specs=nosys.specs -nostartfiles \
	  -Tfirmware/target/mps2.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
	  -Wl,--entry=flight_reset $(filter %.c %.o,$^) -o $@ -lm

EXTRA_PHONY += size-respond
size-respond: deps-target $(RESPOND_ELF) $(BUILD)/arm/flight-example.elf $(BUILD)/arm/patrol-only/agent.o ## what responding (VIGIL_AGENT_RESPOND) adds to the linked patrol core
	@ARM_NM=$(ARM_NM) tools/size-respond.sh $(BUILD)/arm/core $(BUILD)/arm/patrol-only/agent.o \
	  $(BUILD)/arm/flight-example.elf $(RESPOND_AGENT) $(RESPOND_ELF)
size: size-respond
