# SPDX-License-Identifier: BSD-3-Clause
# firmware/vigil.mk - the Vigil core for a make-based firmware.
#
#   include path/to/vigil/firmware/vigil.mk
#   SRC    += $(VIGIL_SRC)
#   CFLAGS += $(VIGIL_CFLAGS) $(VIGIL_CPPFLAGS)
#
# It defines variables only (no rules, no targets), so it can be included
# anywhere in a makefile; it works from any directory. The limits of
# include/vigil/config.h are compile-time: override one with
# -DVIGIL_GRID_MAX_W=64 (for example) in the CFLAGS of every file that
# includes a vigil header, the core's sources and the firmware's alike.
#
#   VIGIL_DIR       the Vigil tree (the folder that holds firmware/ and
#                   include/), "." when included from the tree itself
#   VIGIL_SRC       the core's C sources: every .c under firmware/ except
#                   firmware/target/ (the test runner, flight image, examples)
#   VIGIL_INC       the include directory: #include "vigil/agent.h" etc.
#   VIGIL_CPPFLAGS  -I for it
#   VIGIL_CFLAGS    the flags the core needs: C99; no fused multiply-add, so
#                   results are bit for bit the same on every compiler and
#                   target (the host harness and the Cortex-M4 agree); math
#                   functions that do not set errno (sqrtf inlines to one
#                   instruction on a single-precision FPU)
#   VIGIL_VERSION   the release, from include/vigil/version.h

VIGIL_MK_DIR_ := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
VIGIL_DIR ?= $(patsubst %/,%,$(dir $(VIGIL_MK_DIR_)))
VIGIL_PRE_ := $(if $(filter .,$(VIGIL_DIR)),,$(VIGIL_DIR)/)

VIGIL_SRC := $(sort $(filter-out $(VIGIL_PRE_)firmware/target/%, \
  $(shell find $(VIGIL_PRE_)firmware -name '*.c')))
VIGIL_INC := $(VIGIL_PRE_)include
VIGIL_CPPFLAGS := -I$(VIGIL_INC)
VIGIL_CFLAGS := -std=c99 -ffp-contract=off -fno-math-errno
VIGIL_VERSION := $(shell awk '$$2 ~ /^VIGIL_VERSION_(MAJOR|MINOR|PATCH)$$/ \
  { v = v s $$3; s = "." } END { print v }' $(VIGIL_INC)/vigil/version.h)
