# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/sim.mk - the swarm harness (host_sim/): its library, the LCM
# types, the programs (host_sim/apps/), runs and the harness tests.
##@ Swarm harness

SIM_DIR   := $(BUILD)/sim
SIM_GEN   := $(BUILD)/lcmgen
SIM_TYPES := $(sort $(wildcard host_sim/lcmtypes/*.lcm))
SIM_GEN_C := $(patsubst host_sim/lcmtypes/%.lcm,$(SIM_GEN)/%.c,$(SIM_TYPES))
SIM_GEN_O := $(SIM_GEN_C:$(SIM_GEN)/%.c=$(SIM_DIR)/gen/%.o)
# The harness library: every host_sim/*.c (the programs are in apps/).
SIM_LIB_SRC := $(sort $(wildcard host_sim/*.c))
SIM_LIB_OBJ := $(SIM_LIB_SRC:host_sim/%.c=$(SIM_DIR)/obj/%.o)
SIM_LIB     := $(SIM_DIR)/libvigil-sim.a
SIM_ASAN_LIB_OBJ := $(SIM_LIB_SRC:host_sim/%.c=$(SIM_DIR)/asan/%.o)
SIM_ASAN_LIB := $(SIM_DIR)/libvigil-sim-asan.a
SIM_CFLAGS := $(TEST_WARN) -O2 -g $(INCLUDES) -Ihost_sim -Ifirmware/target/flight \
  -I$(SIM_GEN) $(EXTRA_CFLAGS)
# lcm-gen's C does not pass the strict flags; it gets its own.
SIM_GEN_CFLAGS := -std=gnu99 -O2 -g -Wall -Wno-pedantic -Wno-unused-parameter -I$(SIM_GEN)
SIM_LIBS  := -llcm -lm
SIM_UNIT_TESTS := $(BUILD)/host/test_sim_scenario $(BUILD)/host/test_sim_radio \
  $(BUILD)/host/test_sim_counters $(BUILD)/host/test_sim_control \
  $(BUILD)/host/test_sim_metrics $(BUILD)/host/test_link
SIM_PROGS := vigil-sim vigil-node vigil-logcheck vigil-replay vigil-mav
SIM_BINS  := $(SIM_PROGS:%=$(SIM_DIR)/%)
SIM_SCENARIO ?= host_sim/scenarios/urban6.ini
# make sim writes SIM_OUT/<the scenario's [world] name>/
SIM_OUT ?= out
SPY_DIR   := $(BUILD)/spy
SPY_JAR   := $(SPY_DIR)/vigil-lcmtypes.jar
LCM_JAR   ?= /usr/share/java/lcm.jar
# The output directory of SIM_SCENARIO's run under DIR: DIR/<its [world]
# name>, as vigil-sim --print-dir says (any file name). $(call sim_dir,DIR)
sim_dir = $$($(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out $(1) --print-dir)
SPY_LOG   ?=
SPY_SPEED ?= 1
SPY_MODE  ?= log

EXTRA_PHONY += sim sim-build test-sim test-modes sim-target sim-hosts sim-netns2 sweep spy test-spy deps-sim deps-spy \
  deps-browser test-replay

deps-sim:
	@$(BOOTSTRAP) sim

$(SIM_GEN)/.stamp: $(SIM_TYPES) | deps-sim
	@rm -rf $(SIM_GEN) && mkdir -p $(SIM_GEN)
	lcm-gen -c --c-cpath $(SIM_GEN) --c-hpath $(SIM_GEN) $(SIM_TYPES)
	@touch $@

$(SIM_GEN_C): $(SIM_GEN)/.stamp
	@:

$(SIM_DIR)/gen/%.o: $(SIM_GEN)/%.c
	@mkdir -p $(@D)
	$(CC) $(SIM_GEN_CFLAGS) -c $< -o $@

$(SIM_DIR)/obj/%.o: host_sim/%.c $(SIM_GEN)/.stamp
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) -MMD -MP -c $< -o $@

# The same harness with ASan + UBSan over the sanitized core, for test-sim.
$(SIM_DIR)/asan/%.o: host_sim/%.c $(SIM_GEN)/.stamp
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) $(HOST_DBG) -MMD -MP -c $< -o $@

$(SIM_LIB): $(SIM_LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^
$(SIM_ASAN_LIB): $(SIM_ASAN_LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

# replay.html (host_sim/replay/, docs/replay.md): the page's template and
# script go into the programs through a generated header.
REPLAY_GEN := $(SIM_DIR)/replay
REPLAY_H   := $(REPLAY_GEN)/replay_tpl.h
REPLAY_OBJ := $(SIM_DIR)/obj/replay/replay.o
REPLAY_ASAN_OBJ := $(SIM_DIR)/asan/replay/replay.o
$(REPLAY_H): host_sim/replay/replay.html.in host_sim/replay/replay.js tools/scripts/embed-replay.sh
	@mkdir -p $(@D)
	tools/scripts/embed-replay.sh host_sim/replay/replay.html.in host_sim/replay/replay.js $@
$(REPLAY_OBJ) $(REPLAY_ASAN_OBJ): $(REPLAY_H)
$(REPLAY_OBJ) $(REPLAY_ASAN_OBJ): SIM_CFLAGS += -I$(REPLAY_GEN)

# A harness program: its main in host_sim/apps/, the harness library, the
# LCM types and the core. $(call sim_prog,BIN,MAIN_OBJ,HARNESS_LIB,CORE_LIB[,FLAGS])
define sim_prog
$(1): $(2) $(3) $(SIM_GEN_O) $(4)
	$$(CC) $(5) $$^ -o $$@ $(SIM_LIBS)
endef
# vigil-sim names the plot script of this source tree when run elsewhere
$(SIM_DIR)/obj/apps/vigil_sim.o $(SIM_DIR)/asan/apps/vigil_sim.o: \
  SIM_CFLAGS += -DVIGIL_SRC_DIR='"$(CURDIR)"'
$(eval $(call sim_prog,$(SIM_DIR)/vigil-sim,$(SIM_DIR)/obj/apps/vigil_sim.o $(REPLAY_OBJ),$(SIM_LIB),$(REL_LIB)))
$(eval $(call sim_prog,$(SIM_DIR)/vigil-node,$(SIM_DIR)/obj/apps/vigil_node.o,$(SIM_LIB),$(REL_LIB)))
$(eval $(call sim_prog,$(SIM_DIR)/vigil-logcheck,$(SIM_DIR)/obj/apps/vigil_logcheck.o,,))
# A second process on a distributed run's channels (tests/sim/test_control.sh).
$(SIM_DIR)/obj/tests/%.o: tests/support/%.c $(SIM_GEN)/.stamp
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) -MMD -MP -c $< -o $@
$(eval $(call sim_prog,$(SIM_DIR)/lcm-forge,$(SIM_DIR)/obj/tests/lcm_forge.o,$(SIM_LIB),$(REL_LIB)))
$(eval $(call sim_prog,$(SIM_DIR)/vigil-sim-asan,$(SIM_DIR)/asan/apps/vigil_sim.o $(REPLAY_ASAN_OBJ),$(SIM_ASAN_LIB),$(HOST_LIB),$(HOST_DBG)))
$(SIM_DIR)/vigil-replay: $(SIM_DIR)/obj/apps/vigil_replay.o $(REPLAY_OBJ)
	$(CC) $^ -o $@ -lm
# MAVLink capture decoder and frame writer (the core's mavlink module only).
$(SIM_DIR)/vigil-mav: $(SIM_DIR)/obj/apps/vigil_mav.o $(REL_LIB)
	$(CC) $^ -o $@ -lm

sim-build: deps-sim $(SIM_BINS)

sim: sim-build ## run SIM_SCENARIO (urban6 + non-cooperative baseline): summary, data and figures (FIG=png,pdf,svg) in SIM_OUT/<world name>/
	@$(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out $(SIM_OUT)
	@d=$(call sim_dir,$(SIM_OUT)) && FIG='$(FIG)' tools/plot/plot_sim.sh "$$d"

test-sim: sim-build deps-host deps-target deps-spy deps-browser ## harness tests: units, determinism, faults, scenario errors, udpm in a namespace, log replay, emulated UAVs
test-sim: $(SIM_LIB_OBJ) $(SIM_UNIT_TESTS) $(SIM_DIR)/vigil-sim-asan $(SIM_DIR)/lcm-forge $(GIFCHECK) $(UAV_ELF) $(UAV_UART_ELF) $(SPY_JAR)
	@fail=0; tools/scripts/check-cycles.sh harness $(SIM_LIB_OBJ) || fail=1; \
	for t in $(SIM_UNIT_TESTS); do \
	  echo "== $$t"; $$t || fail=1; done; \
	t0=$$(date +%s); for t in tests/sim/test_*.sh; do \
	  echo "== $$t"; a=$$(date +%s); BUILD=$(BUILD) sh $$t || fail=1; \
	  echo "== $$t: $$(( $$(date +%s) - a )) s"; done; \
	echo "harness scripts: $$(( $$(date +%s) - t0 )) s in all"; \
	if [ $$fail -ne 0 ]; then echo "harness tests: FAILED"; exit 1; fi; \
	echo "harness tests: all passed"

# MODES_SLICE=K/N runs every N-th mission from the K-th; MODES_DURATION
# seconds of each scenario (600); MODES_STRICT=1 also fails on a refusal.
MODES_SLICE ?= 1/1
MODES_DURATION ?= 600
MODES_STRICT ?= 0
test-modes: sim-build deps-target $(UAV_ELF) ## every mission x mode (in-process, distributed 1 shard a UAV and 2, --target 1, distributed --target 1): outputs against the in-process run, a table
	@MODES_DURATION=$(MODES_DURATION) MODES_STRICT=$(MODES_STRICT) MODES_IMAGE=$(UAV_ELF) \
	  tools/scripts/test-modes.sh $(SIM_DIR) $(MODES_SLICE)

# ---- replay.html in a headless browser (tests/sim/test_replay.sh) -------------
# Chromium and zlib (for the screenshot reader, tests/support/pngstat.c) come
# from tools/scripts/bootstrap.sh browser. When they cannot be installed the
# test says so and skips; with VIGIL_REQUIRE_BROWSER=1 it fails instead.
PNGSTAT := $(BUILD)/rel/pngstat
$(PNGSTAT): $(BUILD)/rel/obj/tests/support/pngstat.o
	$(CC) $(HOST_REL) $^ -o $@ -lz
deps-browser:
	@if $(BOOTSTRAP) browser; then $(MAKE) --no-print-directory $(PNGSTAT); else \
	  echo "deps-browser: Chromium or zlib could not be installed (tools/scripts/bootstrap.sh browser)" >&2; fi
test-replay: sim-build deps-browser ## replay.html in headless Chromium: it draws, its slider, UAVs and events match the run, no script error, a 50-UAV hour in 20 MB and 5 s
	@echo "== tests/sim/test_replay.sh"; BUILD=$(BUILD) sh tests/sim/test_replay.sh

sim-hosts: sim-build ## the world and 3 node hosts (ip netns on a bridge), urban6; netns-hosts.sh --cut K:AT:FOR cuts a link
	@host_sim/scripts/netns-hosts.sh $(SIM_DIR) $(SIM_SCENARIO) out/hosts

sim-netns2: sim-build ## two emulated hosts (ip netns + veth): 3 vigil-nodes on each, frames cross the veth
	@host_sim/scripts/netns2.sh $(SIM_DIR) host_sim/scenarios/perimeter6.ini out/netns2

sim-target: sim-build deps-target $(UAV_ELF) ## urban6 with all six UAVs on emulated Cortex-M4s (the flight image on QEMU), cmp against the host run
	@$(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out out/host --quiet
	@$(SIM_DIR)/vigil-sim $(SIM_SCENARIO) --out out/target --target all \
	  --target-image $(UAV_ELF) --quiet
	@h=$(call sim_dir,out/host); t=$(call sim_dir,out/target); fail=0; \
	for f in tracks.csv timeseries.csv idleness.csv summary.txt results.txt info.csv \
	    tracks_noncoop.csv vigil.lcmlog; do \
	  if cmp -s $$h/$$f $$t/$$f; then echo "  $$f: byte-identical"; \
	  else echo "  $$f: DIFFERS"; fail=1; fi; \
	done; \
	sed 's/^/  /' $$t/wallclock.txt; \
	awk '/^\[uav/ { u = $$2; sub(/\]/, "", u) } /^instr_per_tick_mean/ { m[u] = $$3 } /^instr_per_tick_max/ { x[u] = $$3 } \
	  /^stack_used/ { s[u] = $$3 } END { for (k in m) printf "  UAV %s instructions per tick: mean %s, worst %s; stack %s B\n", k, m[k], x[k], s[k] }' \
	  $$t/target.txt | sort; \
	echo "  per-UAV counters: $$t/target.txt"; exit $$fail

# ---- parameter sweeps (host_sim/apps/vigil-sweep) ----------------------------
# A sweep resumes: run it again after an interruption and only the runs
# that had not finished are done; a finished sweep does no work.
SWEEP ?=
SWEEP_JOBS ?=
SWEEP_OUT ?= out/sweeps
sweep: sim-build ## parameter sweep SWEEP=host_sim/sweeps/NAME.ini: parallel, resumable; runs.csv, summary.csv (95 % t intervals), PNGs in out/sweeps/NAME/
	@if [ -z "$(SWEEP)" ]; then echo "make sweep: give SWEEP=host_sim/sweeps/NAME.ini (one of: $(notdir $(filter-out %_base.ini,$(wildcard host_sim/sweeps/*.ini))))" >&2; exit 2; fi
	@host_sim/apps/vigil-sweep $(SWEEP) --sim $(SIM_DIR)/vigil-sim --out $(SWEEP_OUT) $(if $(SWEEP_JOBS),--jobs $(SWEEP_JOBS))

# ---- lcm-spy with the Vigil types ---------------------------------------------
#   make spy                 replay SPY_LOG (default: the last make sim's
#                            SIM_OUT/<world name>/vigil.lcmlog, run first if missing)
#                            at SPY_SPEED x real time into lcm-spy
#   make spy SPY_MODE=run    lcm-spy on a distributed run of SIM_SCENARIO
#   make test-spy            headless: Xvfb, a replayed log, OCR of the screenshot
# Both in a private network namespace (tools/scripts/spy.sh). Java types from
# host_sim/lcmtypes/*.lcm by lcm-gen -j, in one jar; the Debian packages
# come from tools/scripts/bootstrap.sh spy.

deps-spy:
	@$(BOOTSTRAP) spy

$(SPY_JAR): $(SIM_TYPES) | deps-spy
	@rm -rf $(SPY_DIR)/java $(SPY_DIR)/classes && mkdir -p $(SPY_DIR)/java $(SPY_DIR)/classes
	lcm-gen -j --jpath $(SPY_DIR)/java $(SIM_TYPES)
	javac -nowarn -d $(SPY_DIR)/classes -cp $(LCM_JAR) $$(find $(SPY_DIR)/java -name '*.java' | sort)
	jar cf $@ -C $(SPY_DIR)/classes .

spy: deps-spy sim-build $(SPY_JAR) ## lcm-spy with the Vigil types: a replayed log (SPY_LOG, SPY_SPEED) or a distributed run (SPY_MODE=run), in a private namespace
	@if [ "$(SPY_MODE)" = run ]; then \
	  LCM_JAR=$(LCM_JAR) tools/scripts/spy.sh $(SPY_JAR) run $(SIM_DIR) $(SIM_SCENARIO) out/spy; \
	else \
	  log='$(SPY_LOG)'; \
	  if [ -z "$$log" ]; then log=$(call sim_dir,$(SIM_OUT))/vigil.lcmlog; \
	    [ -f "$$log" ] || $(MAKE) --no-print-directory sim || exit 1; fi; \
	  LCM_JAR=$(LCM_JAR) tools/scripts/spy.sh $(SPY_JAR) log "$$log" $(SPY_SPEED); \
	fi

test-spy: deps-spy sim-build $(SPY_JAR) ## lcm-spy headless (Xvfb, a replayed log): OCR of the screenshot finds the decoded Vigil types
	@echo "== tests/sim/test_spy.sh"; BUILD=$(BUILD) SPY_JAR=$(SPY_JAR) sh tests/sim/test_spy.sh
