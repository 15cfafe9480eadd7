# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/install.mk - make install, uninstall and test-install.
#
#   make install PREFIX=/usr/local DESTDIR=
#     include/vigil/*.h                the public headers, and
#     include/vigil/limits_installed.h the limits the libraries were built
#                                      with, pinned (config.h checks them
#                                      when VIGIL_INSTALLED is defined)
#     lib/libvigil.a                   the release host build ($(REL_LIB))
#     lib/libvigil-cortex-m4f.a        the Cortex-M4F build ($(ARM_LIB))
#     lib/pkgconfig/vigil.pc, vigil-cortex-m4f.pc
#     lib/cmake/vigil/                 find_package(vigil): vigil::vigil,
#                                      vigil::vigil-cortex-m4f
#     bin/vigil-sim, vigil-node, vigil-sweep, vigil-replay, vigil-mav
#     share/vigil/install-manifest.txt what was written, for uninstall
# Limits given at build time (make install EXTRA_CFLAGS="-DVIGIL_GRID_MAX_W=64
# ...") are pinned and carried by the package flags. Generated files are
# made under $(BUILD)/install/.
##@ Install

PREFIX  ?= /usr/local
DESTDIR ?=
INST_DIR := $(BUILD)/install
INST_ROOT = $(DESTDIR)$(PREFIX)
# The limits the libraries are built with, when not the defaults.
INST_LIMITS := $(filter -DVIGIL_%,$(EXTRA_CFLAGS))
INST_PIN := $(INST_DIR)/include/vigil/limits_installed.h
INST_PC  := $(INST_DIR)/vigil.pc $(INST_DIR)/vigil-cortex-m4f.pc
INST_CMAKE := $(addprefix $(INST_DIR)/cmake/,vigilConfig.cmake vigilConfigVersion.cmake \
  vigil-targets.cmake vigil-cortex-m4f-targets.cmake)
INST_SWEEP := $(INST_DIR)/vigil-sweep
# The prefix the generated files name: a rebuild when it changes.
INST_STAMP := $(INST_DIR)/prefix
$(shell mkdir -p $(INST_DIR) && echo '$(PREFIX)' | cmp -s - $(INST_STAMP) || \
  echo '$(PREFIX)' > $(INST_STAMP))

# MODE:SOURCE:DEST, DEST relative to the prefix
INST_FILES := \
  $(foreach h,$(sort $(wildcard include/vigil/*.h)),644:$(h):$(h)) \
  644:$(INST_PIN):include/vigil/limits_installed.h \
  644:$(REL_LIB):lib/libvigil.a \
  644:$(ARM_LIB):lib/libvigil-cortex-m4f.a \
  $(foreach f,$(INST_PC),644:$(f):lib/pkgconfig/$(notdir $(f))) \
  $(foreach f,$(INST_CMAKE),644:$(f):lib/cmake/vigil/$(notdir $(f))) \
  755:$(SIM_DIR)/vigil-sim:bin/vigil-sim \
  755:$(SIM_DIR)/vigil-node:bin/vigil-node \
  755:$(SIM_DIR)/vigil-replay:bin/vigil-replay \
  755:$(SIM_DIR)/vigil-mav:bin/vigil-mav \
  755:$(INST_SWEEP):bin/vigil-sweep

ARM_PC_FLAGS := $(ARM_ARCH)
EXTRA_PHONY += install uninstall test-install install-files install-check deps-install

# Refused before anything is built or written: a prefix the package files
# could not name (relative, or with white space), and limits given in a
# form the pinning does not read (it reads -DVIGIL_NAME=VALUE words only,
# so "-D NAME", -U, -include or -imacros could change a limit unpinned).
INST_BAD_FLAGS := $(sort $(filter -D -U -U% -include -imacros,$(EXTRA_CFLAGS)) \
  $(filter -D%,$(filter-out -DVIGIL_%,$(EXTRA_CFLAGS))))
install-check:
	@case "$(PREFIX)" in /*) ;; *) echo "make install: PREFIX '$(PREFIX)' is not an absolute path" >&2; exit 2 ;; esac
	@case "$(DESTDIR)$(PREFIX)" in *[[:space:]]*) echo "make install: DESTDIR and PREFIX may not hold white space ('$(DESTDIR)$(PREFIX)')" >&2; exit 2 ;; esac
	@$(if $(INST_BAD_FLAGS),echo "make install: EXTRA_CFLAGS may give limits as -DVIGIL_NAME=VALUE words only (not '$(INST_BAD_FLAGS)')" >&2; exit 2,:)

deps-install:
	@$(BOOTSTRAP) install

$(INST_PIN): tools/scripts/limits-header.sh $(wildcard include/vigil/*.h) $(CONFIG_STAMP) | deps-host
	@mkdir -p $(@D)
	tools/scripts/limits-header.sh include $(CC) $(INST_LIMITS) > $@.tmp && mv $@.tmp $@

# $(call inst_pc,NAME,DESCRIPTION,FLAGS)
define inst_pc
$(INST_DIR)/$(1).pc: tools/cmake/vigil.pc.in firmware/vigil.mk include/vigil/version.h $(INST_STAMP) $(CONFIG_STAMP)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@NAME@|$(1)|g' -e 's|@VERSION@|$(VIGIL_VERSION)|' \
	  -e 's|@DESCRIPTION@|$(2)|' -e 's|@CFLAGS@|$(strip -DVIGIL_INSTALLED $(INST_LIMITS) $(3))|' $$< > $$@
endef
$(eval $(call inst_pc,vigil,Vigil swarm coverage and patrolling core (host build),))
$(eval $(call inst_pc,vigil-cortex-m4f,Vigil swarm coverage and patrolling core (Cortex-M4F hard float),$(ARM_PC_FLAGS)))

$(INST_DIR)/cmake/vigilConfig.cmake $(INST_DIR)/cmake/vigilConfigVersion.cmake: \
    $(INST_DIR)/cmake/%: tools/cmake/%.in include/vigil/version.h
	@mkdir -p $(@D)
	sed 's|@VERSION@|$(VIGIL_VERSION)|g' $< > $@
# $(call inst_targets,NAME,OPTIONS): the imported target vigil::NAME
INST_SEMI := ;
INST_SP := $(subst ,, )
define inst_targets
$(INST_DIR)/cmake/$(1)-targets.cmake: tools/cmake/vigil-targets.cmake.in $(CONFIG_STAMP)
	@mkdir -p $$(@D)
	sed -e 's|@NAME@|$(1)|g' \
	  -e 's|@DEFINITIONS@|$(subst $(INST_SP),$(INST_SEMI),$(strip VIGIL_INSTALLED $(INST_LIMITS:-D%=%)))|' \
	  -e 's|@OPTIONS@|$(subst $(INST_SP),$(INST_SEMI),$(strip $(2)))|' $$< > $$@
endef
$(eval $(call inst_targets,vigil,))
$(eval $(call inst_targets,vigil-cortex-m4f,$(ARM_PC_FLAGS)))

# The installed vigil-sweep knows its version and runs the installed vigil-sim.
$(INST_SWEEP): host_sim/apps/vigil-sweep include/vigil/version.h $(INST_STAMP)
	sed -e 's|^VIGIL_VERSION=$$|VIGIL_VERSION=$(VIGIL_VERSION)|' \
	  -e 's|SIM=build/sim/vigil-sim|SIM=$(PREFIX)/bin/vigil-sim|' \
	  -e 's|(default build/sim/vigil-sim)|(default $(PREFIX)/bin/vigil-sim)|' $< > $@
	@grep -q '^VIGIL_VERSION=$(VIGIL_VERSION)$$' $@ || { echo "$@: no version line to set" >&2; exit 1; }

INST_SOURCES := $(foreach f,$(INST_FILES),$(word 2,$(subst :, ,$(f))))
install-files: install-check $(INST_SOURCES)

install: deps-host deps-target deps-sim install-files ## headers, libvigil.a (release host build), libvigil-cortex-m4f.a, .pc files, the CMake package, the programs into DESTDIR+PREFIX (/usr/local)
	@printf '%s\n' $(INST_FILES) > $(INST_DIR)/files.list
	@tools/scripts/install-files.sh install "$(INST_ROOT)" $(INST_DIR)/files.list

uninstall: install-check ## remove exactly what make install wrote into DESTDIR+PREFIX (its manifest), and the folders it made
	@tools/scripts/install-files.sh uninstall "$(INST_ROOT)"

test-install: deps-install install-files ## install into a DESTDIR under build/, build and run a consumer out of tree (pkg-config; CMake config and pkg-config; Cortex-M4F via vigil.mk and CMake), uninstall
	@BUILD=$(BUILD) MAKE="$(MAKE)" CC="$(CC)" ARM_CC="$(ARM_CC)" PREFIX="$(PREFIX)" \
	  EXTRA_CFLAGS="$(EXTRA_CFLAGS)" \
	  QEMU_RUN="$(QEMU_RUN)" QEMU_TIMEOUT=$(QEMU_TIMEOUT) sh tests/install/test-install.sh
