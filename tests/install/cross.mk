# SPDX-License-Identifier: BSD-3-Clause
# tests/install/cross.mk - the consumer program for a Cortex-M4F, built
# as a make-based firmware builds the core: through firmware/vigil.mk.
# Run from a directory outside the tree (make test-install does):
#   make -f VIGIL/tests/install/cross.mk VIGIL=VIGIL
# The image runs on QEMU mps2-an386 (semihosting), with the startup code and
# linker script of the Vigil test runner.
include $(VIGIL)/firmware/vigil.mk

ARM_CC ?= arm-none-eabi-gcc
ARCH   := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CFLAGS := $(ARCH) -Os -ffunction-sections -fdata-sections -Wall -Wextra -Werror \
  $(VIGIL_CFLAGS) $(VIGIL_CPPFLAGS)
RUNNER := $(VIGIL_DIR)/firmware/target/runner
SRC    := $(VIGIL_SRC) $(VIGIL_DIR)/tests/install/consumer.c $(RUNNER)/startup.c
OBJ    := $(patsubst $(VIGIL_DIR)/%.c,obj/%.o,$(SRC))

consumer.elf: $(OBJ)
	$(ARM_CC) $(ARCH) --specs=rdimon.specs -T$(RUNNER)/mps2.ld -Wl,--gc-sections \
	  -Wl,--no-warn-rwx-segments $^ -o $@ -lm

obj/%.o: $(VIGIL_DIR)/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(CFLAGS) -c $< -o $@
