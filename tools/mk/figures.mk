# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/figures.mk - plans and runs drawn (tools/plot/): gnuplot for the
# figures, text for places a PNG cannot go.
#
#   make plan-figure            out/plan/urban.* (merged), urban_paper.*
#                               and the polygon cases beside the baseline
#   make plan-plot PLAN_CASE=holes160 PLAN_METHOD=paper   any named case
#   make plan-ascii PLAN_CASE=urban6                      the same in text
#   make sim-frame FRAME=K      frame K of the last make sim's swarm.gif
#   make doc-figures            the small PNGs of docs/figures.md, docs/img/
# FIG=png,pdf,svg (the default) picks the formats of every figure
# (tools/plot/figlib.sh).
##@ Figures

PLAN_PLOT   := $(BUILD)/rel/plot_plan
PLAN_ASCII  := $(BUILD)/rel/plan_ascii
PLAN_OUT    ?= out/plan
PLAN_CASE   ?= urban6
PLAN_METHOD ?= merged
FRAME       ?= 1
FIG         ?= png,pdf,svg
ALL_EXTRA   += $(PLAN_PLOT) $(PLAN_ASCII)
EXTRA_PHONY += plan-figure plan-plot poly-figure plan-ascii sim-frame doc-figures

$(eval $(call rel_tool,$(PLAN_PLOT),tools/plot/plot_plan.c))
$(eval $(call rel_tool,$(PLAN_ASCII),tools/plot/plan_ascii.c))
# tests/sim/test_figures.sh draws a plan and a polygon case too
test-sim: $(PLAN_PLOT) $(POLY_BENCH_HOST)

plan-figure: deps-all $(PLAN_PLOT) poly-figure ## render the urban block's plans and the polygon cases to out/plan/ (gnuplot; FIG formats)
	@mkdir -p $(PLAN_OUT)
	$(PLAN_PLOT) $(PLAN_OUT) urban urban6 merged
	$(PLAN_PLOT) $(PLAN_OUT) urban_paper urban6 paper
	@FIG='$(FIG)' tools/plot/draw_gp.sh $(PLAN_OUT) urban
	@FIG='$(FIG)' tools/plot/draw_gp.sh $(PLAN_OUT) urban_paper

plan-plot: deps-all $(PLAN_PLOT) ## render PLAN_CASE with PLAN_METHOD to out/plan/<case>_<method>.png (.pdf, .svg: FIG)
	@mkdir -p $(PLAN_OUT)
	$(PLAN_PLOT) $(PLAN_OUT) $(PLAN_CASE)_$(PLAN_METHOD) $(PLAN_CASE) $(PLAN_METHOD)
	@FIG='$(FIG)' tools/plot/draw_gp.sh $(PLAN_OUT) $(PLAN_CASE)_$(PLAN_METHOD)

poly-figure: deps-all $(POLY_BENCH_HOST) ## polygon plans (core beside the completed baseline) to out/plan/<case>.png (.pdf, .svg: FIG)
	@mkdir -p $(PLAN_OUT)
	@for c in cityblock lfield star urban6poly; do \
	  $(POLY_BENCH_HOST) plot $$c $(PLAN_OUT) || exit 1; \
	  FIG='$(FIG)' tools/plot/draw_gp.sh $(PLAN_OUT) $$c || exit 1; \
	done

plan-ascii: deps-host $(PLAN_ASCII) ## draw PLAN_CASE (default urban6) with PLAN_METHOD in text
	@$(PLAN_ASCII) $(PLAN_CASE) $(PLAN_METHOD)

sim-frame: deps-sim sim-build ## frame FRAME of the last make sim's swarm.gif as SIM_OUT/<world name>/swarm_FRAME.png (.pdf, .svg: FIG)
	@n=$(call sim_dir,$(SIM_OUT)) || exit 1; \
	  [ -f "$$n/swarm.txt" ] || { echo "sim-frame: no $$n/swarm.txt: run make sim first"; exit 1; }; \
	  for f in $$(echo '$(FIG)' | tr ',' ' '); do \
	    tools/plot/plot_swarm.sh "$$n" --frame $(FRAME) "$$n/swarm_$(FRAME).$$f" || exit 1; done

# docs/figures.md shows one figure of each kind: the PNGs at DOC_DPI, from
# urban6, urban6-respond, the urban6 plan and the cityblock polygon case,
# drawn in $(BUILD)/docfig/ and copied to docs/img/fig-*.png.
DOC_DPI ?= 110
DOCFIG  := $(BUILD)/docfig
DOC_SIM_FIGS := positions area_idleness segment_error info_flags map heatmap
doc-figures: deps-sim sim-build $(PLAN_PLOT) $(POLY_BENCH_HOST) ## the PNGs of docs/figures.md (one of each kind) into docs/img/
	@rm -rf $(DOCFIG) && mkdir -p $(DOCFIG)
	@$(SIM_DIR)/vigil-sim host_sim/scenarios/urban6.ini --out $(DOCFIG) --quiet --no-log --no-gif
	@$(SIM_DIR)/vigil-sim host_sim/scenarios/urban6-respond.ini --out $(DOCFIG) --quiet --no-log --no-gif
	@FIG=png FIG_DPI=$(DOC_DPI) tools/plot/plot_sim.sh $(DOCFIG)/urban6
	@FIG=png FIG_DPI=$(DOC_DPI) tools/plot/plot_respond.sh $(DOCFIG)/urban6-respond
	@tools/plot/plot_swarm.sh $(DOCFIG)/urban6 --frame 48 docs/img/urban6-swarm.png
	@$(PLAN_PLOT) $(DOCFIG) plan-urban6 urban6 merged > /dev/null
	@FIG=png FIG_DPI=$(DOC_DPI) tools/plot/draw_gp.sh $(DOCFIG) plan-urban6
	@$(POLY_BENCH_HOST) plot cityblock $(DOCFIG) > /dev/null
	@FIG=png FIG_DPI=$(DOC_DPI) tools/plot/draw_gp.sh $(DOCFIG) cityblock
	@for f in $(DOC_SIM_FIGS); do cp $(DOCFIG)/urban6/$$f.png docs/img/fig-$$f.png; done
	@for f in respond_map respond_timeline; do cp $(DOCFIG)/urban6-respond/$$f.png docs/img/fig-$$f.png; done
	@cp $(DOCFIG)/plan-urban6.png docs/img/fig-plan.png
	@cp $(DOCFIG)/cityblock.png docs/img/fig-poly.png
	@ls -l docs/img/*.png | awk '{ printf "  %s: %d bytes\n", $$NF, $$5 }'
