# grid module: host tools, benchmark and per-suite extra sources.

test_grid_map_EXTRA := tools/mapload.c tools/grid_layouts.c tools/pgopt.c

GRID_BENCH_SRC := tools/bench_grid.c tools/gridsim.c tools/pgopt.c tools/mapload.c \
  tools/grid_layouts.c
GRID_BENCH := $(BUILD)/rel/bench_grid
GRID_PGOPT := $(BUILD)/rel/pg_opt
GRID_CHECK := $(BUILD)/rel/grid_check

ALL_EXTRA += $(GRID_BENCH) $(GRID_PGOPT) $(GRID_CHECK)
EXTRA_PHONY += bench-grid grid-check grid-sizeof

$(GRID_BENCH): $(patsubst %.c,$(BUILD)/rel/obj/%.o,$(GRID_BENCH_SRC)) $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(GRID_PGOPT): $(patsubst %.c,$(BUILD)/rel/obj/%.o,tools/pg_opt.c tools/pgopt.c \
    tools/mapload.c tools/grid_layouts.c) $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

$(GRID_CHECK): $(patsubst %.c,$(BUILD)/rel/obj/%.o,tools/grid_check.c tools/mapload.c \
    tools/grid_layouts.c) $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

bench-grid: deps-host $(GRID_BENCH) ## seed 001 Tables I-II, maps (MAPS=<dir>), radio range
	$(GRID_BENCH) $(MAPS)

grid-check: deps-host $(GRID_CHECK) $(GRID_PGOPT) ## check the M0-M3 layouts and the committed p_ij table
	$(GRID_CHECK) tools/grids
	$(GRID_PGOPT) m1-6-6 grid_p_m1_6x6 | cmp - tools/grids/m1-6-6.p.h && \
	  echo "tools/grids/m1-6-6.p.h: matches tools/pg_opt output"

# RAM of the grid state at 32x32 and 16x16 (compiled twice with other limits).
grid-sizeof: deps-host ## sizeof(grid state / workspace) at 32x32 and 16x16
	@mkdir -p $(BUILD)/grid-sizeof
	@for n in 32 16; do \
	  $(CC) $(TEST_WARN) $(INCLUDES) -DVIGIL_GRID_MAX_W=$$n -DVIGIL_GRID_MAX_H=$$n \
	    tools/grid_sizeof.c -o $(BUILD)/grid-sizeof/grid_sizeof_$$n && \
	  $(BUILD)/grid-sizeof/grid_sizeof_$$n; \
	done

# The limits a build really has (header and linked library), for
# tools/check-rebuild.sh.
GRID_PROBE := $(BUILD)/rel/limits_probe
$(GRID_PROBE): $(BUILD)/rel/obj/tools/limits_probe.o $(BUILD)/rel/libvigil.a
	$(CC) $(HOST_REL) $^ -o $@ -lm

EXTRA_PHONY += check-limits
check-limits: deps-host ## rebuild with other limits (64x64, 255x255, out of range): no stale objects
	@MAKE="$(MAKE)" CHECK_BUILD=$(BUILD)/check-rebuild tools/check-rebuild.sh

EXTRA_PHONY += bench-grid-check
bench-grid-check: deps-host $(GRID_BENCH) $(GRID_PGOPT) ## bench-grid on broken maps: one message each, the rest run, non-zero exit
	@MAKE="$(MAKE)" BUILD=$(BUILD) tools/check-bench-grid.sh
