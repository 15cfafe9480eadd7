# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/target.mk - what runs on the Cortex-M4F: the CMocka runner on
# QEMU mps2-an386 (firmware/target/runner/), the flight image
# (firmware/target/flight/) and the examples (firmware/target/examples/).
##@ Target

TARGET_SUITES := $(foreach s,$(SUITES),$(if $(test_$(s)_HOSTONLY),,$(s)))
ARM_TESTS  := $(TARGET_SUITES:%=$(BUILD)/arm/test_%.elf)
CMOCKA_SRC := $(BUILD)/cmocka-src
ARM_CMOCKA := $(BUILD)/arm/cmocka.o
ARM_START  := $(BUILD)/arm/startup.o
UAV_ELF    := $(BUILD)/arm/uav.elf
UAV_UART_ELF := $(BUILD)/arm/uav-uart.elf
EXTRA_PHONY += test-target

GRID_COMPACT_ARM := $(GRID_COMPACT_SUITES:%=$(GRID_COMPACT_BUILD)/arm/test_%.elf)

test-target: deps-target $(ARM_TESTS) ## the same suites on QEMU mps2-an386 (Cortex-M4F), and a 64x64 grid in the compact layout
	+@$(GRID_COMPACT_MAKE) $(GRID_COMPACT_ARM)
	@fail=0; for t in $(ARM_TESTS) $(GRID_COMPACT_ARM); do \
	  echo "== $$t (qemu mps2-an386)"; \
	  timeout $(QEMU_TIMEOUT) $(QEMU_RUN) -kernel $$t </dev/null; rc=$$?; \
	  if [ $$rc -eq 124 ]; then echo "$$t: emulator hung (timeout $(QEMU_TIMEOUT) s)"; fi; \
	  if [ $$rc -ne 0 ]; then echo "$$t: exit status $$rc"; fail=1; fi; \
	done; \
	if [ $$fail -ne 0 ]; then echo "target tests: FAILED"; exit 1; fi; \
	echo "target tests: all $(words $(ARM_TESTS) $(GRID_COMPACT_ARM)) suites passed on Cortex-M4"

# ---- the runner: CMocka built from source, startup, semihosting --------------

$(CMOCKA_SRC)/src/cmocka.c:
	@tools/scripts/fetch-cmocka-src.sh $(CMOCKA_SRC)

$(ARM_CMOCKA): $(CMOCKA_SRC)/src/cmocka.c firmware/target/runner/cmocka_config.h | deps-target
	@mkdir -p $(@D)
	cp firmware/target/runner/cmocka_config.h $(BUILD)/arm/config.h
	$(ARM_CC) $(ARM_ARCH) -O2 -g -std=gnu99 -D_POSIX_C_SOURCE=200809L -DHAVE_CONFIG_H \
	  -I$(BUILD)/arm -I$(CMOCKA_SRC)/include -w -c $< -o $@

$(ARM_START): firmware/target/runner/startup.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -O2 -g -std=c99 -Wall -Wextra -Werror -c $< -o $@

# Test and benchmark objects for the target (tests/, tools/).
$(BUILD)/arm/obj/%.o: %.c $(CMOCKA_SRC)/src/cmocka.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_TEST) $(TOOL_INCLUDES) -I$(CMOCKA_SRC)/include $(EXTRA_CFLAGS) \
	  -MMD -MP -c $< -o $@

# $(call arm_runner_elf,ELF,OBJECTS): link objects with the core, startup
# and the MPS2 script into a semihosting image.
define arm_runner_elf
$(1): $(2) $(ARM_LIB) $(ARM_START) $(ARM_LD_MPS2)
	$$(ARM_CC) $$(ARM_LDFLAGS) $$(filter %.o %.a,$$^) -o $$@ -lm
endef

# ---- the flight image ---------------------------------------------------------

UAV_CFLAGS := $(ARM_ARCH) -Os -std=c99 -pedantic -Wall -Wextra -Werror -Wconversion \
  -Wdouble-promotion -Wshadow -Wvla -Wstack-usage=1024 -fstack-usage -fcallgraph-info=su \
  -ffunction-sections -fdata-sections -fno-common -ffp-contract=off -fno-math-errno
$(BUILD)/arm/uav/uav_image.o: firmware/target/flight/uav_image.c \
    firmware/target/flight/uav_proto.h $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(UAV_CFLAGS) $(INCLUDES) -c $< -o $@
$(BUILD)/arm/uav/uav_image_uart.o: firmware/target/flight/uav_image.c \
    firmware/target/flight/uav_proto.h $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(UAV_CFLAGS) -DUAV_LINK_UART=1 $(INCLUDES) -c $< -o $@
# uav.elf talks to the harness over semihosting (a message a trap);
# uav-uart.elf over UART0, as a board without a debugger must
$(UAV_ELF): $(BUILD)/arm/uav/uav_image.o $(ARM_LIB) firmware/target/flight/uav.ld
	$(ARM_CC) $(ARM_ARCH) $(ARM_IMAGE_LD) -Tfirmware/target/flight/uav.ld \
	  -Wl,--print-memory-usage $(BUILD)/arm/uav/uav_image.o $(ARM_LIB) -o $@ -lm
$(UAV_UART_ELF): $(BUILD)/arm/uav/uav_image_uart.o $(ARM_LIB) firmware/target/flight/uav.ld
	$(ARM_CC) $(ARM_ARCH) $(ARM_IMAGE_LD) -Tfirmware/target/flight/uav.ld \
	  $(BUILD)/arm/uav/uav_image_uart.o $(ARM_LIB) -o $@ -lm

firmware: $(UAV_ELF) $(UAV_UART_ELF)

# ---- the examples: minimal linked images, for what the core costs in flash ---

# The patrol-only agent in a linked image, and the same with the responder.
FLIGHT_EXAMPLE := $(BUILD)/arm/flight-example.elf
FLIGHT_EXAMPLE_RESPOND := $(BUILD)/arm/flight-example-respond.elf
$(FLIGHT_EXAMPLE): EXAMPLE_AGENT := $(AGENT_PATROL_ONLY)
$(FLIGHT_EXAMPLE): EXAMPLE_DEFS := -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=0
$(FLIGHT_EXAMPLE): $(AGENT_PATROL_ONLY)
$(FLIGHT_EXAMPLE_RESPOND): EXAMPLE_AGENT := $(AGENT_PATROL_RESPOND)
$(FLIGHT_EXAMPLE_RESPOND): EXAMPLE_DEFS := -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=1
$(FLIGHT_EXAMPLE_RESPOND): $(AGENT_PATROL_RESPOND)
$(FLIGHT_EXAMPLE) $(FLIGHT_EXAMPLE_RESPOND): firmware/target/examples/flight_example.c \
    $(PATROL_ONLY_OBJ) | deps-target
	$(ARM_CC) $(ARM_IMAGE) $(EXAMPLE_DEFS) $(INCLUDES) $(EXTRA_CFLAGS) $(ARM_IMAGE_LD) \
	  -T$(ARM_LD_MPS2) -Wl,--entry=flight_reset $< $(EXAMPLE_AGENT) $(PATROL_ONLY_OBJ) -o $@ -lm

# firmware/target/examples/plan_example.c three ways: the methods paper and
# merged only, sweep only, and all three (link maps kept). Each image gets
# its own firmware/plan/plan.c, the entry point, compiled with the methods it
# carries (VIGIL_PLAN_WITH_RECT, VIGIL_PLAN_WITH_SWEEP) into an archive of
# its own linked before the core's, so the map names it plan.o as well.
PLAN_IMG_DIR := $(BUILD)/arm/plan-image
PLAN_IMAGES  := $(PLAN_IMG_DIR)/rect.elf $(PLAN_IMG_DIR)/poly.elf $(PLAN_IMG_DIR)/both.elf
$(PLAN_IMG_DIR)/rect.elf: PLAN_IMG_DEFS := -DVIGIL_PLAN_WITH_RECT=1 -DVIGIL_PLAN_WITH_SWEEP=0
$(PLAN_IMG_DIR)/poly.elf: PLAN_IMG_DEFS := -DVIGIL_PLAN_WITH_RECT=0 -DVIGIL_PLAN_WITH_SWEEP=1
$(PLAN_IMG_DIR)/both.elf: PLAN_IMG_DEFS := -DVIGIL_PLAN_WITH_RECT=1 -DVIGIL_PLAN_WITH_SWEEP=1
$(PLAN_IMAGES): $(PLAN_IMG_DIR)/%.elf: firmware/target/examples/plan_example.c firmware/plan/plan.c \
    $(ARM_LIB) | deps-target
	@mkdir -p $(@D)/$*
	$(ARM_CC) $(ARM_CORE) $(PLAN_IMG_DEFS) $(INCLUDES) $(EXTRA_CFLAGS) -c firmware/plan/plan.c \
	  -o $(@D)/$*/plan.o
	@rm -f $(@D)/$*/libplan-entry.a
	$(ARM_AR) rcs $(@D)/$*/libplan-entry.a $(@D)/$*/plan.o
	$(ARM_CC) $(ARM_IMAGE) $(PLAN_IMG_DEFS) $(INCLUDES) $(EXTRA_CFLAGS) $(ARM_IMAGE_LD) \
	  -T$(ARM_LD_MPS2) -Wl,--entry=plan_reset -Wl,-Map=$(@:.elf=.map) $< \
	  $(@D)/$*/libplan-entry.a $(ARM_LIB) -o $@ -lm

# firmware/target/examples/mav_example.c: the MAVLink module as a companion
# uses it, in a linked image (link map kept) for make size.
MAV_IMAGE := $(BUILD)/arm/mav-image/mav.elf
$(MAV_IMAGE): firmware/target/examples/mav_example.c $(ARM_LIB) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_IMAGE) $(INCLUDES) $(EXTRA_CFLAGS) $(ARM_IMAGE_LD) \
	  -T$(ARM_LD_MPS2) -Wl,--entry=mav_reset -Wl,-Map=$(@:.elf=.map) $< $(ARM_LIB) -o $@ -lm

# firmware/target/examples/ap_example.c: the autopilot module over MAVLink
# as a companion runs it, in a linked image (link map kept) for make size.
AP_IMAGE := $(BUILD)/arm/ap-image/ap.elf
$(AP_IMAGE): firmware/target/examples/ap_example.c $(ARM_LIB) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_IMAGE) $(INCLUDES) $(EXTRA_CFLAGS) $(ARM_IMAGE_LD) \
	  -T$(ARM_LD_MPS2) -Wl,--entry=ap_reset -Wl,-Map=$(@:.elf=.map) $< $(ARM_LIB) -o $@ -lm

# ---- the suites on the target (tests.mk declares them) -----------------------
$(foreach s,$(TARGET_SUITES),$(eval $(call arm_runner_elf,$(BUILD)/arm/test_$(s).elf,\
  $(patsubst %.c,$(BUILD)/arm/obj/%.o,$(call suite_src,$(s)) $(test_$(s)_EXTRA)) $(ARM_CMOCKA))))
