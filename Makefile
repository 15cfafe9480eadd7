# Vigil - swarm coverage, patrolling and search: firmware core + host harness.
#
# Every variable below can be overridden on the command line
# (make test CC=clang, make firmware ARM_CC=...). Lines with "## " after a
# target are listed by `make help`. Module-specific targets (benchmarks, the
# simulator) live in tools/mk/*.mk and are included below.

SHELL := /bin/sh
.DEFAULT_GOAL := all
.SUFFIXES:
.DELETE_ON_ERROR:

BUILD   ?= build
ifeq ($(origin CC),default)
CC      := gcc
endif
ARM_CC  ?= arm-none-eabi-gcc
ARM_AR  ?= arm-none-eabi-ar
ARM_NM  ?= arm-none-eabi-nm
ARM_SIZE ?= arm-none-eabi-size
AR      ?= ar
QEMU    ?= qemu-system-arm
QEMU_TIMEOUT ?= 120
BOOTSTRAP ?= tools/bootstrap.sh

# The core: every firmware/*.c is a module with a header in include/vigil/.
MODULES ?= $(sort $(patsubst firmware/%.c,%,$(wildcard firmware/*.c)))
# The suites: every tests/test_*.c is one CMocka executable.
SUITES  ?= $(sort $(patsubst tests/test_%.c,%,$(wildcard tests/test_*.c)))

# ---- flags ------------------------------------------------------------------

# Strict flags for the core, on host and target alike.
CORE_WARN := -std=c99 -pedantic -Wall -Wextra -Werror -Wundef -Wcast-qual \
  -Wconversion -Wdouble-promotion -Wmissing-prototypes -Wstrict-prototypes \
  -Wshadow -Wvla -Wpointer-arith -Wcast-align -Wformat=2 -Wnull-dereference \
  -fno-math-errno -fno-common -ffp-contract=off
# Tests and host tools: strict, but they may print doubles.
TEST_WARN := -std=gnu99 -Wall -Wextra -Werror -Wno-double-promotion -fno-common -ffp-contract=off
INCLUDES  := -Iinclude

HOST_SAN  := -fsanitize=address,undefined -fno-sanitize-recover=all \
  -fno-omit-frame-pointer
HOST_DBG  := -O1 -g $(HOST_SAN)
HOST_REL  := -O2 -g
EXTRA_CFLAGS ?=

ARM_ARCH  := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_CORE  := $(ARM_ARCH) -Os -ffunction-sections -fdata-sections \
  -Wstack-usage=512 -fstack-usage -fcallgraph-info=su $(CORE_WARN)
ARM_TEST  := $(ARM_ARCH) -O2 -g -ffunction-sections -fdata-sections \
  -D_POSIX_C_SOURCE=200809L $(TEST_WARN)
ARM_LDFLAGS := $(ARM_ARCH) --specs=rdimon.specs -Tfirmware/target/mps2.ld \
  -Wl,--gc-sections -Wl,--no-warn-rwx-segments
QEMU_RUN  := $(QEMU) -M mps2-an386 -cpu cortex-m4 -nographic -monitor none \
  -semihosting-config enable=on,target=native

# ---- the core libraries (fragments may use these names) ----------------------

HOST_OBJ := $(MODULES:%=$(BUILD)/host/core/%.o)
REL_OBJ  := $(MODULES:%=$(BUILD)/rel/core/%.o)
ARM_OBJ  := $(MODULES:%=$(BUILD)/arm/core/%.o)
HOST_LIB := $(BUILD)/host/libvigil.a
REL_LIB  := $(BUILD)/rel/libvigil.a
ARM_LIB  := $(BUILD)/arm/libvigil.a
# Rewritten only when the module list changes, so that an archive built from
# a subset (MODULES="...") is rebuilt when the full set is asked for again.
MODULES_STAMP := $(BUILD)/modules.list
$(shell mkdir -p $(BUILD) && echo '$(MODULES)' | cmp -s - $(MODULES_STAMP) || \
  echo '$(MODULES)' > $(MODULES_STAMP))

# The flags that change what an object means: compilers and EXTRA_CFLAGS,
# which is where limit overrides go (make EXTRA_CFLAGS="-DVIGIL_GRID_MAX_W=64
# -DVIGIL_GRID_MAX_H=64"). The stamp is rewritten only when they change, and
# every object under $(BUILD) that exists then depends on it (see the end of
# this file), so a build with other limits recompiles everything instead of
# linking objects made with the old ones. tools/check-rebuild.sh tests this.
CONFIG_FLAGS := CC=$(CC) ARM_CC=$(ARM_CC) EXTRA_CFLAGS=$(strip $(EXTRA_CFLAGS))
CONFIG_STAMP := $(BUILD)/config.flags
ifneq ($(file <$(CONFIG_STAMP)),$(CONFIG_FLAGS))
$(file >$(CONFIG_STAMP),$(CONFIG_FLAGS))
endif

# ---- module fragments (may add to *_EXTRA, ALL_EXTRA, EXTRA_PHONY, targets) --

# test_<suite>_EXTRA: extra sources (host and target) a suite links with.
# test_<suite>_HOSTONLY = 1: the suite does not run on the target.
# Fragments are included here, before the lists below that read their
# variables; a prerequisite list in a fragment is expanded when read, so it
# can use the library names above but not HOST_TESTS or TARGET_SUITES.
include $(sort $(wildcard tools/mk/*.mk))

# ---- derived lists ----------------------------------------------------------

HOST_TESTS := $(SUITES:%=$(BUILD)/host/test_%)
TARGET_SUITES := $(foreach s,$(SUITES),$(if $(test_$(s)_HOSTONLY),,$(s)))
ARM_TESTS := $(TARGET_SUITES:%=$(BUILD)/arm/test_%.elf)
CMOCKA_SRC := $(BUILD)/cmocka-src
ARM_CMOCKA := $(BUILD)/arm/cmocka.o
ARM_START  := $(BUILD)/arm/startup.o

# ---- entry points -----------------------------------------------------------

.PHONY: all test test-host test-target firmware size help deps-host \
  deps-target deps-all clean check-core $(EXTRA_PHONY)

all: deps-host $(HOST_LIB) $(REL_LIB) $(ALL_EXTRA) ## host build of the core library and tools

test: test-host ## every CMocka suite on the host (ASan+UBSan, -Werror)

test-host: deps-host check-core $(HOST_TESTS)
	@fail=0; for t in $(HOST_TESTS); do \
	  echo "== $$t"; $$t || fail=1; \
	done; \
	if [ $$fail -ne 0 ]; then echo "host tests: FAILED"; exit 1; fi; \
	echo "host tests: all $(words $(HOST_TESTS)) suites passed"

firmware: deps-target $(ARM_LIB) ## libvigil.a for Cortex-M4F (-Os, strict)

test-target: deps-target $(ARM_TESTS) ## the same suites on QEMU mps2-an386 (Cortex-M4F)
	@fail=0; for t in $(ARM_TESTS); do \
	  echo "== $$t (qemu mps2-an386)"; \
	  timeout $(QEMU_TIMEOUT) $(QEMU_RUN) -kernel $$t </dev/null; rc=$$?; \
	  if [ $$rc -eq 124 ]; then echo "$$t: emulator hung (timeout $(QEMU_TIMEOUT) s)"; fi; \
	  if [ $$rc -ne 0 ]; then echo "$$t: exit status $$rc"; fail=1; fi; \
	done; \
	if [ $$fail -ne 0 ]; then echo "target tests: FAILED"; exit 1; fi; \
	echo "target tests: all $(words $(ARM_TESTS)) suites passed on Cortex-M4"

size: deps-target $(ARM_LIB) $(BUILD)/arm/sizeof.o $(BUILD)/arm/sizeof16.o $(BUILD)/arm/patrol-only/agent.o $(BUILD)/arm/patrol-only/sizeof.o $(BUILD)/arm/flight-example.elf ## flash/RAM per module, stack frames, struct sizes, no-heap check
	@ARM_SIZE=$(ARM_SIZE) ARM_NM=$(ARM_NM) tools/size-report.sh $(ARM_LIB) $(BUILD)/arm/core \
	  $(BUILD)/arm/sizeof.o $(BUILD)/arm/sizeof16.o $(BUILD)/arm/patrol-only \
	  $(BUILD)/arm/flight-example.elf

check-core: ## grep the core for host-only headers, heap, stdio and double
	@tools/check-core.sh

help: ## list the targets
	@grep -hE '^[a-zA-Z0-9_.-]+:.*## ' $(MAKEFILE_LIST) | \
	  sed 's/:[^#]*## /\t/' | awk -F'\t' '{ printf "  make %-14s %s\n", $$1, $$2 }'

clean: ## remove build/ and out/
	rm -rf $(BUILD) out

deps-host:
	@$(BOOTSTRAP) host
deps-target:
	@$(BOOTSTRAP) target
deps-all:
	@$(BOOTSTRAP) all

# ---- host core --------------------------------------------------------------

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

# Host objects of tests and their extra sources (tests/, tools/, host_sim/).
$(BUILD)/host/obj/%.o: %.c | deps-host
	@mkdir -p $(@D)
	$(CC) $(TEST_WARN) $(HOST_DBG) $(INCLUDES) -Itests $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/rel/obj/%.o: %.c | deps-host
	@mkdir -p $(@D)
	$(CC) $(TEST_WARN) $(HOST_REL) $(INCLUDES) -Itests $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

define host_test_rule
$(BUILD)/host/test_$(1): $(BUILD)/host/obj/tests/test_$(1).o \
    $(patsubst %.c,$(BUILD)/host/obj/%.o,$(test_$(1)_EXTRA)) $(HOST_LIB)
	$$(CC) $(HOST_DBG) $$^ -o $$@ -lcmocka -lm
endef
$(foreach s,$(SUITES),$(eval $(call host_test_rule,$(s))))


# ---- target -----------------------------------------------------------------

# The patrol core (what a patrol-only flight firmware links) is tuned for
# size: not inlining static functions called once saves about 80 B there,
# but costs the planner 270 B and stack, so it is applied per module.
ARM_TUNE := -fno-inline-functions-called-once
PATROL_CORE := patrol info wire agent
$(PATROL_CORE:%=$(BUILD)/arm/core/%.o) $(BUILD)/arm/patrol-only/agent.o: ARM_MODULE_FLAGS := $(ARM_TUNE)

$(BUILD)/arm/core/%.o: firmware/%.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CORE) $(ARM_MODULE_FLAGS) $(INCLUDES) $(EXTRA_CFLAGS) -MMD -MP -c $< -o $@

$(ARM_LIB): $(ARM_OBJ) $(MODULES_STAMP)
	@rm -f $@
	$(ARM_AR) rcs $@ $(ARM_OBJ)

$(BUILD)/arm/sizeof.o: tools/sizeof_target.c $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -fno-common $(INCLUDES) -c $< -o $@
$(BUILD)/arm/sizeof16.o: tools/sizeof_target.c $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -fno-common $(INCLUDES) -DVIGIL_GRID_MAX_W=16 -DVIGIL_GRID_MAX_H=16 -c $< -o $@

# A patrol-only agent (VIGIL_AGENT_GRID=0), for the patrol core's footprint.
$(BUILD)/arm/patrol-only/agent.o: firmware/agent.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CORE) $(ARM_MODULE_FLAGS) $(INCLUDES) $(EXTRA_CFLAGS) -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=0 -c $< -o $@
$(BUILD)/arm/patrol-only/sizeof.o: tools/sizeof_target.c $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -fno-common $(INCLUDES) -DVIGIL_AGENT_GRID=0 -c $< -o $@

# The same agent in a minimal linked image (nano newlib, --gc-sections):
# what the patrol core really costs in flash once unused code is dropped.
PATROL_ONLY_OBJ := $(patsubst %,$(BUILD)/arm/core/%.o,patrol info wire path rng err) \
  $(BUILD)/arm/patrol-only/agent.o
$(BUILD)/arm/flight-example.elf: firmware/target/flight_example.c $(PATROL_ONLY_OBJ) | deps-target
	$(ARM_CC) $(ARM_ARCH) -Os -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
	  -DVIGIL_AGENT_GRID=0 -DVIGIL_AGENT_RESPOND=0 $(INCLUDES) $(EXTRA_CFLAGS) --specs=nano.specs --specs=nosys.specs -nostartfiles \
	  -Tfirmware/target/mps2.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
	  -Wl,--entry=flight_reset $< $(PATROL_ONLY_OBJ) -o $@ -lm

$(CMOCKA_SRC)/src/cmocka.c:
	@tools/fetch-cmocka-src.sh $(CMOCKA_SRC)

$(ARM_CMOCKA): $(CMOCKA_SRC)/src/cmocka.c firmware/target/cmocka_config.h | deps-target
	@mkdir -p $(@D)
	cp firmware/target/cmocka_config.h $(BUILD)/arm/config.h
	$(ARM_CC) $(ARM_ARCH) -O2 -g -std=gnu99 -D_POSIX_C_SOURCE=200809L -DHAVE_CONFIG_H \
	  -I$(BUILD)/arm -I$(CMOCKA_SRC)/include -w -c $< -o $@

$(ARM_START): firmware/target/startup.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -O2 -g -std=c99 -Wall -Wextra -Werror -c $< -o $@

$(BUILD)/arm/obj/%.o: %.c $(CMOCKA_SRC)/src/cmocka.c | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_TEST) $(INCLUDES) -Itests -I$(CMOCKA_SRC)/include $(EXTRA_CFLAGS) \
	  -MMD -MP -c $< -o $@

define arm_test_rule
$(BUILD)/arm/test_$(1).elf: $(BUILD)/arm/obj/tests/test_$(1).o \
    $(patsubst %.c,$(BUILD)/arm/obj/%.o,$(test_$(1)_EXTRA)) $(ARM_LIB) $(ARM_CMOCKA) \
    $(ARM_START) firmware/target/mps2.ld
	$$(ARM_CC) $(ARM_LDFLAGS) $$(filter %.o %.a,$$^) -o $$@ -lm
endef
$(foreach s,$(TARGET_SUITES),$(eval $(call arm_test_rule,$(s))))

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# Objects built before the flags changed are out of date (CONFIG_STAMP above).
BUILT_OBJ := $(shell find $(BUILD) -name '*.o' 2>/dev/null)
ifneq ($(BUILT_OBJ),)
$(BUILT_OBJ): $(CONFIG_STAMP)
endif
