# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/size.mk - what the core costs on the Cortex-M4F, held to budgets:
# flash and RAM per module, stack frames and depths, the size of each public
# state struct, the patrol core and the planners in linked images, the
# flight image's memory map, and no reference to the heap.
##@ Size

SIZEOF_OBJ   := $(BUILD)/arm/sizeof.o
SIZEOF16_OBJ := $(BUILD)/arm/sizeof16.o
SIZEOF_PO    := $(BUILD)/arm/patrol-only/sizeof.o
SIZEOF64_OBJ := $(BUILD)/arm/sizeof64.o
SIZEOF128_OBJ := $(BUILD)/arm/sizeof128.o
$(SIZEOF16_OBJ): SIZEOF_DEFS := -DVIGIL_GRID_MAX_W=16 -DVIGIL_GRID_MAX_H=16
$(SIZEOF64_OBJ): SIZEOF_DEFS := -DVIGIL_GRID_MAX_W=64 -DVIGIL_GRID_MAX_H=64
$(SIZEOF128_OBJ): SIZEOF_DEFS := -DVIGIL_GRID_MAX_W=128 -DVIGIL_GRID_MAX_H=128
$(SIZEOF_PO): SIZEOF_DEFS := -DVIGIL_AGENT_GRID=0
# the compact grid layout (VIGIL_GRID_COMPACT) at the same sizes
GRID_SIZES := 16 32 64 128
SIZEOF_COMPACT := $(GRID_SIZES:%=$(BUILD)/arm/sizeof-compact%.o)
$(SIZEOF_COMPACT): $(BUILD)/arm/sizeof-compact%.o: tools/bench/sizeof_target.c $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -fno-common $(INCLUDES) -DVIGIL_GRID_MAX_W=$* -DVIGIL_GRID_MAX_H=$* \
	  -DVIGIL_GRID_COMPACT=1 -c $< -o $@
$(SIZEOF_OBJ) $(SIZEOF16_OBJ) $(SIZEOF64_OBJ) $(SIZEOF128_OBJ) $(SIZEOF_PO): tools/bench/sizeof_target.c $(wildcard include/vigil/*.h) | deps-target
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -fno-common $(INCLUDES) $(SIZEOF_DEFS) -c $< -o $@

EXTRA_PHONY += size size-respond size-image grid-sizeof

size: deps-target $(ARM_LIB) size-respond size-image ## flash/RAM per module, stack frames, struct sizes, linked images, no-heap check
size: $(SIZEOF_OBJ) $(SIZEOF16_OBJ) $(SIZEOF64_OBJ) $(SIZEOF128_OBJ) $(SIZEOF_COMPACT) $(AGENT_PATROL_ONLY) $(SIZEOF_PO) $(FLIGHT_EXAMPLE) $(PLAN_IMAGES) $(MAV_IMAGE) $(AP_IMAGE)
	@VIGIL_PLAN_IMAGES="$(PLAN_IMAGES:.elf=.map)" VIGIL_MAV_IMAGE="$(MAV_IMAGE)" VIGIL_AP_IMAGE="$(AP_IMAGE)" ARM_SIZE=$(ARM_SIZE) ARM_NM=$(ARM_NM) \
	  tools/scripts/size-report.sh $(ARM_LIB) $(BUILD)/arm/core \
	  $(SIZEOF_OBJ) $(SIZEOF16_OBJ) $(BUILD)/arm/patrol-only $(FLIGHT_EXAMPLE)
	@echo "== grid state and workspace on the target at W = H = 16, 32, 64, 128 (bytes; budget: compact at 64, 24576 for both)"
	@st=0; for o in full:$(SIZEOF16_OBJ):16 full:$(SIZEOF_OBJ):32 full:$(SIZEOF64_OBJ):64 full:$(SIZEOF128_OBJ):128 \
	  $(foreach n,$(GRID_SIZES),compact:$(BUILD)/arm/sizeof-compact$(n).o:$(n)); do \
	  lay=$${o%%:*}; f=$${o#*:}; n=$${f##*:}; f=$${f%:*}; \
	  s=$$($(ARM_NM) -S $$f | awk '$$4 == "vigil_sizeof_grid" { print $$2 }'); \
	  w=$$($(ARM_NM) -S $$f | awk '$$4 == "vigil_sizeof_grid_ws" { print $$2 }'); \
	  s=$$((0x$$s)); w=$$((0x$$w)); mark=; \
	  if [ $$lay = compact ] && [ $$n -eq 64 ]; then \
	    if [ $$((s + w)) -le 24576 ]; then mark="  <= 24576: ok"; else mark="  > 24576: OVER BUDGET"; st=1; fi; \
	  fi; \
	  printf '  %-7s %3dx%-3d state %7d  workspace %7d  sum %7d  (%d + %d B per 100 cells)%s\n' \
	    $$lay $$n $$n $$s $$w $$((s + w)) $$((100 * s / (n * n))) $$((100 * w / (n * n))) "$$mark"; \
	done; \
	if [ $$st -ne 0 ]; then echo "size: the compact grid layout at 64 x 64 is over its budget"; exit 1; fi

size-respond: deps-target $(FLIGHT_EXAMPLE_RESPOND) $(FLIGHT_EXAMPLE) $(AGENT_PATROL_ONLY) ## what responding (VIGIL_AGENT_RESPOND) adds to the linked patrol core
	@ARM_NM=$(ARM_NM) tools/scripts/size-respond.sh $(BUILD)/arm/core $(AGENT_PATROL_ONLY) \
	  $(FLIGHT_EXAMPLE) $(AGENT_PATROL_RESPOND) $(FLIGHT_EXAMPLE_RESPOND)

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
	@awk -v entry=uav_reset -f tools/scripts/stack-depth.awk $(ARM_OBJ:.o=.ci) $(BUILD)/arm/uav/uav_image.ci

# RAM of the grid state at 32x32 and 16x16 (compiled twice with other limits).
grid-sizeof: deps-host ## sizeof(grid state / workspace) at 32x32 and 16x16
	@mkdir -p $(BUILD)/grid-sizeof
	@for n in 32 16; do \
	  $(CC) $(TEST_WARN) $(INCLUDES) -DVIGIL_GRID_MAX_W=$$n -DVIGIL_GRID_MAX_H=$$n \
	    tools/bench/grid_sizeof.c -o $(BUILD)/grid-sizeof/grid_sizeof_$$n && \
	  $(BUILD)/grid-sizeof/grid_sizeof_$$n; \
	done
