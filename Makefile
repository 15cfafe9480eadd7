# SPDX-License-Identifier: BSD-3-Clause
# Vigil - swarm coverage, patrolling and search: firmware core + host harness.
#
# The one entry point. Every variable below can be overridden on the command
# line (make test CC=clang, make firmware ARM_CC=...). The rules live in
# tools/mk/, one fragment per stage, included in this order:
#   core.mk     the core library: host (sanitized, release) and Cortex-M4F
#   tests.mk    the CMocka suites on the host and the source checks: make test
#   target.mk   the Cortex-M4F runner, flight image and examples; test-target
#   sim.mk      the swarm harness and its programs: make sim, make test-sim
#   bench.mk    benchmarks: tables, non-zero exit on a missed target
#   fuzz.mk     libFuzzer harnesses
#   figures.mk  plans, runs and animations drawn
#   size.mk     flash, RAM and stack on the target, held to budgets
#   install.mk  make install, uninstall, test-install
# A rule line "target: ... ## text" is listed by `make help` under the
# "##@" heading of its fragment.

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
BOOTSTRAP ?= tools/scripts/bootstrap.sh

# The core: every .c under firmware/ but firmware/target/ is part of it
# (firmware/plan/ holds the coverage planner's files); the module's name is
# its path below firmware/ without .c. Public headers: include/vigil/.
# The list is the one firmware/vigil.mk gives a firmware's own build.
include firmware/vigil.mk
CORE_SRC := $(VIGIL_SRC)
MODULES  ?= $(patsubst firmware/%.c,%,$(CORE_SRC))
# The suites: every tests/core/test_*.c and tests/sim/test_*.c is one
# CMocka executable, named after its file.
SUITE_SRC := $(sort $(wildcard tests/core/test_*.c tests/sim/test_*.c))
SUITES    ?= $(patsubst test_%.c,%,$(notdir $(SUITE_SRC)))
suite_src  = $(filter %/test_$(1).c,$(SUITE_SRC))

# ---- flags ------------------------------------------------------------------

# Strict flags for the core, on host and target alike.
CORE_WARN := -std=c99 -pedantic -Wall -Wextra -Werror -Wundef -Wcast-qual \
  -Wconversion -Wdouble-promotion -Wmissing-prototypes -Wstrict-prototypes \
  -Wshadow -Wvla -Wpointer-arith -Wcast-align -Wformat=2 -Wnull-dereference \
  -fno-math-errno -fno-common -ffp-contract=off
# Tests and host tools: strict, but they may print doubles.
TEST_WARN := -std=gnu99 -Wall -Wextra -Werror -Wno-double-promotion -fno-common -ffp-contract=off
INCLUDES  := -Iinclude
# Tests and tools also see the test support headers, the planner's private
# header, the harness's library headers (the map loader, the checked close)
# and the benchmarks' and baselines' headers.
TOOL_INCLUDES := $(INCLUDES) -Itests/support -Itests/fixtures/grids -Ifirmware/plan \
  -Ihost_sim -Itools/bench -Itools/baselines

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
ARM_LD_MPS2 := firmware/target/runner/mps2.ld
ARM_LDFLAGS := $(ARM_ARCH) --specs=rdimon.specs -T$(ARM_LD_MPS2) \
  -Wl,--gc-sections -Wl,--no-warn-rwx-segments
# A bare image (examples, the flight image): nano newlib, no start files.
ARM_IMAGE := $(ARM_ARCH) -Os -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections
ARM_IMAGE_LD := --specs=nano.specs --specs=nosys.specs -nostartfiles \
  -Wl,--gc-sections -Wl,--no-warn-rwx-segments
QEMU_RUN  := $(QEMU) -M mps2-an386 -cpu cortex-m4 -nographic -monitor none \
  -semihosting-config enable=on,target=native

# ---- the core libraries (every fragment may use these names) ----------------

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
# linking objects made with the old ones. tools/scripts/check-rebuild.sh
# tests this.
CONFIG_FLAGS := CC=$(CC) ARM_CC=$(ARM_CC) EXTRA_CFLAGS=$(strip $(EXTRA_CFLAGS))
CONFIG_STAMP := $(BUILD)/config.flags
ifneq ($(file <$(CONFIG_STAMP)),$(CONFIG_FLAGS))
$(file >$(CONFIG_STAMP),$(CONFIG_FLAGS))
endif

##@ Entry points
.PHONY: all help clean deps-host deps-target deps-all
deps-host:
	@$(BOOTSTRAP) host
deps-target:
	@$(BOOTSTRAP) target
deps-all:
	@$(BOOTSTRAP) all

include $(addprefix tools/mk/,core.mk tests.mk target.mk sim.mk bench.mk fuzz.mk \
  figures.mk size.mk install.mk)

.PHONY: $(EXTRA_PHONY)

all: deps-host $(HOST_LIB) $(REL_LIB) $(ALL_EXTRA) ## host build of the core library, the harness and the tools

HELP_FILES := $(filter Makefile tools/mk/%.mk,$(MAKEFILE_LIST))
help: ## list the targets, by stage
	@for f in $(HELP_FILES); do \
	  sed -n 's/^##@ *//p' $$f; \
	  grep -E '^[a-zA-Z0-9_.-]+:.*## ' $$f | sed 's/:[^#]*## /\t/' | \
	    awk -F'\t' '{ printf "  make %-20s %s\n", $$1, $$2 }'; \
	done

clean: ## remove build/ and out/
	rm -rf $(BUILD) out

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# Objects built before the flags changed are out of date (CONFIG_STAMP above).
BUILT_OBJ := $(shell find $(BUILD) -name '*.o' 2>/dev/null)
ifneq ($(BUILT_OBJ),)
$(BUILT_OBJ): $(CONFIG_STAMP)
endif
