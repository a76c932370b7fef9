# SPH hydraulic-jump study. `make help` lists the targets.
CARGO ?= cargo
RELEASE := target/release
VALIDATION_CASES := $(wildcard cases/validation/*.toml)

# The paper study: every case of cases/ that reproduces a test of the paper,
# the longest first, by the wall times of the session 22-23 study (BENCHMARKS.md):
# T1-dx005 (four times the particles, twice the steps, 10 241 s) is nearly as
# long as the other nine together (11 873 s), so with `make -j2` it runs on one
# core while the others follow each other on the second, and the shortest last
# leaves the least of one core idle at the end.
PAPER_CASES := T1-dx005 T1b T5 T3 T2 T4 T7 T6 T1 T1-dx015
RUNS ?= runs
PAPER ?= reports/paper
# Extra `--set` overrides for every paper run, and the spin-up left out of the analysis [s]:
# 30 s: every case starts full (sessions 28-30: the jump 5 cm upstream of the drop, the
# tailgate at yt from t = 0) and is in its final state within 10-20 s; the 30 s window is
# the dry-start study's (sessions 22-25), kept so that studies compare.
SET ?=
SPIN_UP ?= 30
# Threads per run: 1, so that `make -j2 reproduce-paper` runs two cases side by side.
THREADS ?= 1
# Vorticity snapshot times [s] per case (the paper's figures).
SNAPSHOTS_T1 := 6,8,9,12,15
SNAPSHOTS_T1-dx015 := 6,8,9,12,15
SNAPSHOTS_T1-dx005 := 8
SNAPSHOTS_T1b := 15,21,26,30
SNAPSHOTS_T2 := 5,10,12,16
SNAPSHOTS_T4 := 15,18,22,24
SNAPSHOTS_T6 := 30,40,50,60,70,80
SNAPSHOTS_DEFAULT := 10,20,30

.PHONY: FORCE help build test demo validate stability bench lint clean clean-runs reproduce-paper reproduce-paper-quick paper-runs paper-analysis paper-report tailwater-sweep

help:
	@echo "make build     release build of the workspace"
	@echo "make test      cargo test --workspace (what CI runs)"
	@echo "make demo      a short dam break, output in runs/demo"
	@echo "make validate  validation ladder, each case at its spacings -> reports/validation/"
	@echo "make bench     step-loop throughput (particle-steps/s), 1 and 2 threads -> reports/bench/bench.csv"
	@echo "make stability stiff and extreme cases (cases/stability/matrix.toml) -> reports/stability.md"
	@echo "make lint      cargo fmt --check and clippy -D warnings"
	@echo "make reproduce-paper        all paper cases, probes, spectra, figures and reports/paper/REPORT.md"
	@echo "                            (make -j2 runs two cases side by side; only what is out of date reruns)"
	@echo "make reproduce-paper-quick  the same chain at 0.015 m spacing for 8 s, into runs-quick/ and reports/paper-quick/"
	@echo "                            (without the resolution cases T1-dx015, T1-dx005: at 0.015 m they are T1)"
	@echo "make paper-runs             the paper cases' runs only (RUNS/C/frames.parquet; PAPER_CASES=\"T1 T6\" for some)"
	@echo "make paper-analysis         runs, probes, spectra and each case's figures (PAPER_CASES as above)"
	@echo "make paper-report           the study figures and REPORT.md from reports/paper/data (no run)"
	@echo "make tailwater-sweep        SWEEP_CASES at SWEEP_FRACTIONS of their Table 1 tailwater, 100 s each (make -j2: two"
	@echo "                            side by side), probes, and reports/sweep/sweep.svg, sweep.csv (jump type against yt/y1)"
	@echo "make clean                  cargo clean, and the quick study's runs-quick/ and reports/paper-quick/"
	@echo "make clean-runs             delete runs/ (every run, checkpoints included)"

build:
	$(CARGO) build --release --workspace

test:
	$(CARGO) test --workspace

demo: build
	$(RELEASE)/sph-run cases/validation/dam_break.toml --out runs/demo --vtk

# A rung the solver stops is a row of the summary (error NaN); the figures
# are drawn all the same, and the exit status is sph-validate's.
validate: build
	status=0; $(RELEASE)/sph-validate $(VALIDATION_CASES) --runs runs/validation \
	  --summary reports/validation/summary.csv $(VALIDATE_FLAGS) || status=$$?; \
	$(RELEASE)/jump-chart validation reports/validation/summary.csv -o reports/validation && exit $$status

stability: build
	$(RELEASE)/sph-stability cases/stability/matrix.toml --runs runs/stability --report reports/stability.md

bench: build
	$(RELEASE)/sph-bench --csv reports/bench/bench.csv

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

# Only what a build or the quick study makes; runs/ holds hours of simulation
# (and maybe a run in progress): `make clean-runs` deletes it on purpose.
# The committed figures and reports are never deleted here.
clean:
	$(CARGO) clean
	rm -rf runs-quick reports/paper-quick

clean-runs:
	rm -rf runs

# --- The paper study -------------------------------------------------------
# Per case: cases/C.toml -> RUNS/C/frames.parquet (sph-run) -> probes.parquet
# (jump-probe) -> spectra.parquet + stats.parquet (jump-spectra) -> figures
# in PAPER/C/ (jump-chart); then the regime chart and the report.

# The chain runs with -k, so that a case that fails does not hold up the
# others, and the report is written in any case from what there is (a
# missing case is "not run", a missing file "not analysed").
reproduce-paper:
	-$(MAKE) -k paper-analysis
	$(MAKE) paper-report

# The quick chain runs every case at 0.015 m for 8 s, so the resolution
# cases (T1 at 0.015 and 0.005 m) would be T1 again: left out. Its snapshots
# are drawn at 2-8 s, inside its 8 s record.
reproduce-paper-quick:
	$(MAKE) reproduce-paper RUNS=runs-quick PAPER=reports/paper-quick SPIN_UP=3 \
	  SET="--set particles.spacing=0.015 --set time.end=8" SNAPSHOT_TIMES=2,4,6,8 \
	  PAPER_CASES="$(filter-out T1-dx015 T1-dx005,$(PAPER_CASES))"

paper-runs: $(foreach c,$(PAPER_CASES),$(RUNS)/$(c)/frames.parquet)

# A run the solver stopped with a diagnosis (exit 3, e.g. a particle out of
# the density band) is a result, not a failure to retry: the stop is
# deterministic (T3 stopped at the same step, 84.06 s, in two sessions), its
# frames up to the stop are complete, run.json says why, and the report
# shows it; it is analysed as far as it ran. Delete RUNS/C to run it again.
# A run that was killed or interrupted (any other exit) carries on from its
# checkpoint next time (--resume): while RUNS/C/checkpoint.bin exists the
# frames are those of an unfinished run (SIGTERM leaves a readable
# frames.parquet of the frames so far), so the rule runs again whatever the
# files' times.
.SECONDEXPANSION:
$(RUNS)/%/frames.parquet: cases/%.toml $$(if $$(wildcard $(RUNS)/$$*/checkpoint.bin),FORCE) | build
	$(RELEASE)/sph-run $< --out $(RUNS)/$* --threads $(THREADS) --resume $(SET) || \
	  { status=$$?; [ $$status -eq 3 ] && [ -f $@ ] || exit $$status; \
	    echo "$*: stopped by the solver ($(RUNS)/$*/run.json, finished); analysed as far as it ran"; }

# p, u, v from the run's time-averaged bed probes (bed.parquet) when it has them.
$(RUNS)/%/probes.parquet: $(RUNS)/%/frames.parquet
	$(RELEASE)/jump-probe $< -o $@ --spin-up $(SPIN_UP) \
	  $$([ -f $(RUNS)/$*/bed.parquet ] && echo --bed $(RUNS)/$*/bed.parquet)

# The dominant peaks are searched in 0-2 Hz, the band of the paper's spectra:
# above it the bed pressure of the weakly compressible channel is broadband
# acoustic noise (T4, T6 at 50 Hz: 30-90 Pa per bin from 2 to 25 Hz).
PEAK_MAX_HZ ?= 2
$(RUNS)/%/stats.parquet: $(RUNS)/%/probes.parquet
	$(RELEASE)/jump-spectra $< -o $(RUNS)/$* --max-frequency $(PEAK_MAX_HZ)

$(PAPER)/%/pressure.svg: $(RUNS)/%/probes.parquet
	$(RELEASE)/jump-chart series $< -o $(PAPER)/$* --title $*

$(PAPER)/%/pressure_spectra.svg: $(RUNS)/%/stats.parquet
	$(RELEASE)/jump-chart spectra $(RUNS)/$*/spectra.parquet $< -o $(PAPER)/$* --title $*

$(PAPER)/%/snapshots.done: $(RUNS)/%/frames.parquet
	$(RELEASE)/jump-chart snapshots $< --times $(or $(SNAPSHOT_TIMES),$(SNAPSHOTS_$*),$(SNAPSHOTS_DEFAULT)) -o $(PAPER)/$* --title $*
	touch $@

# The report's inputs are kept beside it, in git: each case's run.json and
# its probes, spectra and stats (no frames; about 1 MB per case), so that the
# report can be drawn again, and a case added to it, when runs/ is gone (a new
# machine, session 19). A copy replaces the case's whole set at once.
DATA := $(PAPER)/data
DATA_FILES := run.json probes.parquet spectra.parquet stats.parquet
$(DATA)/%/stats.parquet: $(RUNS)/%/stats.parquet
	mkdir -p $(@D)
	for f in $(DATA_FILES); do cp $(RUNS)/$*/$$f $(@D)/.$$f.tmp || exit 1; done
	for f in $(DATA_FILES); do mv $(@D)/.$$f.tmp $(@D)/$$f; done

PAPER_FIGURES := $(foreach c,$(PAPER_CASES),$(PAPER)/$(c)/pressure.svg $(PAPER)/$(c)/pressure_spectra.svg \
  $(PAPER)/$(c)/snapshots.done $(DATA)/$(c)/stats.parquet)

paper-analysis: $(PAPER_FIGURES)

# The study's figures and the report, from the cases' kept inputs in $(DATA)
# (whatever the cases produced so far). Fig. 9 needs T1 and T1b; the
# resolution figures (spectra; error against cost) take the spacings that ran
# (the second needs two of them). A comparison that cannot
# be drawn (a short run without the 26 cm station, say) is named and left
# out; the report is written all the same.
paper-report: | build
	mkdir -p $(PAPER) $(DATA)
	$(RELEASE)/jump-chart regime --runs $(DATA) -o $(PAPER)/regime.svg
	if [ -f $(DATA)/T1/stats.parquet ] && [ -f $(DATA)/T1b/stats.parquet ]; then \
	  $(RELEASE)/jump-chart compare --label T1a $(DATA)/T1/spectra.parquet --label T1b $(DATA)/T1b/spectra.parquet \
	    --signal p --d 0.26 -o $(PAPER)/fig09_T1a_T1b_p26.svg || echo "$(PAPER)/fig09_T1a_T1b_p26.svg: not drawn (above)"; fi
	set --; for c in T1-dx015 T1 T1-dx005; do [ -f $(DATA)/$$c/stats.parquet ] || continue; \
	  dx=$$(sed -n 's/^ *"spacing": *\([0-9.e-]*\),*$$/\1/p' $(DATA)/$$c/run.json | head -n 1); \
	  set -- "$$@" --label "spacing $${dx:-?} m" $(DATA)/$$c/spectra.parquet; done; \
	if [ $$# -gt 2 ]; then $(RELEASE)/jump-chart compare "$$@" --signal eta_up -o $(PAPER)/resolution_eta_up.svg || \
	  echo "$(PAPER)/resolution_eta_up.svg: not drawn (above)"; fi
	$(RELEASE)/jump-chart resolution --runs $(DATA) -o $(PAPER)/resolution_error_vs_cost.svg || \
	  echo "$(PAPER)/resolution_error_vs_cost.svg: not drawn (above)"
	$(RELEASE)/jump-chart report --runs $(DATA) --validation reports/validation/summary.csv -o $(PAPER)

# The tailwater sweep: where each test's jump types live in the model. Every
# case of SWEEP_CASES runs at each fraction of SWEEP_FRACTIONS of its Table 1
# tailwater (the case file's scene.tailwater_depth; the tailgate holds the new
# depth), into SWEEP/<case>-yt<fraction>/, from the filled start; probes with
# the study's spin-up; then one figure and table of the shares of A-jump,
# wave-jump and B-jump frames against yt/y1 (jump-chart sweep). A run costs
# what its case costs (about 13 min on one thread of session 40's Zen 5 host).
SWEEP ?= runs/sweep
SWEEP_REPORT ?= reports/sweep
SWEEP_CASES ?= T1 T6 T7
SWEEP_FRACTIONS ?= 0.88 0.90 0.92 0.94 0.96 1.00
SWEEP_DIRS := $(foreach c,$(SWEEP_CASES),$(foreach f,$(SWEEP_FRACTIONS),$(SWEEP)/$(c)-yt$(f)))
sweep_case = $(word 1,$(subst -yt, ,$(1)))
sweep_fraction = $(word 2,$(subst -yt, ,$(1)))

$(SWEEP)/%/frames.parquet: cases/$$(call sweep_case,$$*).toml $$(if $$(wildcard $(SWEEP)/$$*/checkpoint.bin),FORCE) | build
	yt=$$(sed -n 's/^tailwater_depth *= *\([0-9.]*\).*/\1/p' $<); \
	[ -n "$$yt" ] || { echo "$<: no scene.tailwater_depth to sweep" >&2; exit 2; }; \
	depth=$$(awk "BEGIN { printf \"%.4f\", $(call sweep_fraction,$*) * $$yt }"); \
	$(RELEASE)/sph-run $< --out $(SWEEP)/$* --threads $(THREADS) --resume $(SET) --set scene.tailwater_depth=$$depth || \
	  { status=$$?; [ $$status -eq 3 ] && [ -f $@ ] || exit $$status; \
	    echo "$*: stopped by the solver ($(SWEEP)/$*/run.json, finished); analysed as far as it ran"; }

$(SWEEP)/%/probes.parquet: $(SWEEP)/%/frames.parquet
	$(RELEASE)/jump-probe $< -o $@ --spin-up $(SPIN_UP) \
	  $$([ -f $(SWEEP)/$*/bed.parquet ] && echo --bed $(SWEEP)/$*/bed.parquet)

tailwater-sweep: $(foreach d,$(SWEEP_DIRS),$(d)/probes.parquet) | build
	$(RELEASE)/jump-chart sweep --runs $(SWEEP_DIRS) -o $(SWEEP_REPORT)

# Keep every intermediate file of the chain (make would delete them otherwise).
.SECONDARY:

FORCE:
