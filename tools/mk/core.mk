# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/core.mk - the core library, three ways: sanitized host objects for
# the tests, release host objects for the harness and tools, Cortex-M4F.
##@ Core

EXTRA_PHONY += firmware

firmware: deps-target $(ARM_LIB) ## the core for Cortex-M4F (-Os, strict) and the flight image

$(BUILD)/host/core/%.o: firmware/%.c | deps-host
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) $(HOST_DBG) $(INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/rel/core/%.o: firmware/%.c | deps-host
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) $(HOST_REL) $(INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(HOST_LIB): $(HOST_OBJ) $(MODULES_STAMP)
	@rm -f $@
	$(AR) rcs $@ $(HOST_OBJ)

$(REL_LIB): $(REL_OBJ) $(MODULES_STAMP)
	@rm -f $@
	$(AR) rcs $@ $(REL_OBJ)

# The patrol core (what a patrol-only flight firmware links) is tuned for
# size: not inlining static functions called once saves about 80 B there,
# but costs the planner 270 B and stack, so it is applied per module.
ARM_TUNE := -fno-inline-functions-called-once
PATROL_CORE := patrol info wire agent
# the autopilot too: 116 B less in the MAVLink + autopilot image (make size)
TUNED_MODULES := $(PATROL_CORE) autopilot
$(TUNED_MODULES:%=$(BUILD)/arm/core/%.o): ARM_MODULE_FLAGS := $(ARM_TUNE)

$(BUILD)/arm/core/%.o: firmware/%.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CORE) $(ARM_MODULE_FLAGS) $(INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(ARM_LIB): $(ARM_OBJ) $(MODULES_STAMP)
	@rm -f $@
	$(ARM_AR) rcs $@ $(ARM_OBJ)

# The agent built without the grid mission and the responder, and with the
# responder only: the patrol-only flight firmware's core (make size).
AGENT_PATROL_ONLY := $(BUILD)/arm/patrol-only/agent.o
AGENT_PATROL_RESPOND := $(BUILD)/arm/patrol-respond/agent.o
$(AGENT_PATROL_ONLY): AGENT_DEFS := -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=0
$(AGENT_PATROL_RESPOND): AGENT_DEFS := -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=1
$(AGENT_PATROL_ONLY) $(AGENT_PATROL_RESPOND): firmware/agent.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CORE) $(ARM_TUNE) $(INCLUDES) $(EXTRA_CFLAGS) $(AGENT_DEFS) -MMD -MP -c $< -o $@
# the modules a patrol-only image links beside that agent
PATROL_ONLY_MODS := patrol info wire path rng err
PATROL_ONLY_OBJ := $(PATROL_ONLY_MODS:%=$(BUILD)/arm/core/%.o)
