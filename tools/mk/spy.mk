# tools/mk/spy.mk - lcm-spy with the Vigil types (issue 10, "lcm-spy works").
#
#   make spy                 replay SPY_LOG (default: the last make sim's
#                            out/<scenario>/vigil.lcmlog, run first if missing)
#                            at SPY_SPEED x real time into lcm-spy
#   make spy SPY_MODE=run    lcm-spy on a distributed run of SIM_SCENARIO
#                            (host_sim/netns.sh, outputs in out/spy/)
#   make test-spy            headless: Xvfb, a replayed log, OCR of the screenshot
#
# Both in a private network namespace (tools/spy.sh). Java types from
# host_sim/lcmtypes/*.lcm by lcm-gen -j, compiled and put in one jar; the
# Debian packages come from tools/bootstrap.sh spy (deps-spy).

SPY_DIR   := $(BUILD)/spy
SPY_JAR   := $(SPY_DIR)/vigil-lcmtypes.jar
LCM_JAR   ?= /usr/share/java/lcm.jar
SPY_LOG_DEFAULT := out/$(basename $(notdir $(SIM_SCENARIO)))/vigil.lcmlog
SPY_LOG   ?= $(SPY_LOG_DEFAULT)
SPY_SPEED ?= 1
SPY_MODE  ?= log
EXTRA_PHONY += spy test-spy deps-spy

deps-spy:
	@$(BOOTSTRAP) spy

$(SPY_JAR): $(SIM_TYPES) | deps-spy
	@rm -rf $(SPY_DIR)/java $(SPY_DIR)/classes && mkdir -p $(SPY_DIR)/java $(SPY_DIR)/classes
	lcm-gen -j --jpath $(SPY_DIR)/java $(SIM_TYPES)
	javac -nowarn -d $(SPY_DIR)/classes -cp $(LCM_JAR) $$(find $(SPY_DIR)/java -name '*.java' | sort)
	jar cf $@ -C $(SPY_DIR)/classes .

spy: deps-spy sim-build $(SPY_JAR) ## lcm-spy with the Vigil types: a replayed log (SPY_LOG, SPY_SPEED) or a distributed run (SPY_MODE=run), in a private namespace
	@if [ "$(SPY_MODE)" = run ]; then \
	  LCM_JAR=$(LCM_JAR) tools/spy.sh $(SPY_JAR) run $(SIM_DIR) $(SIM_SCENARIO) out/spy; \
	else \
	  if [ ! -f "$(SPY_LOG)" ] && [ "$(SPY_LOG)" = "$(SPY_LOG_DEFAULT)" ]; then \
	    $(MAKE) --no-print-directory sim || exit 1; fi; \
	  LCM_JAR=$(LCM_JAR) tools/spy.sh $(SPY_JAR) log $(SPY_LOG) $(SPY_SPEED); \
	fi

test-spy: deps-spy sim-build $(SPY_JAR) ## lcm-spy headless (Xvfb, a replayed log): OCR of the screenshot finds the decoded Vigil types
	@echo "== tests/sim/test_spy.sh"; BUILD=$(BUILD) SPY_JAR=$(SPY_JAR) sh tests/sim/test_spy.sh

# make test-sim runs tests/sim/test_spy.sh too (its glob): it needs the jar.
test-sim: deps-spy $(SPY_JAR)
