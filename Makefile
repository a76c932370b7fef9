# SPH hydraulic-jump study. `make help` lists the targets.
CARGO ?= cargo
RELEASE := target/release
VALIDATION_CASES := $(wildcard cases/validation/*.toml)

.PHONY: help build test demo validate lint clean

help:
	@echo "make build     release build of the workspace"
	@echo "make test      cargo test --workspace (what CI runs)"
	@echo "make demo      a short dam break, output in runs/demo"
	@echo "make validate  validation ladder at three resolutions -> reports/validation/"
	@echo "make lint      cargo fmt --check and clippy -D warnings"

build:
	$(CARGO) build --release --workspace

test:
	$(CARGO) test --workspace

demo: build
	$(RELEASE)/sph-run cases/validation/dam_break.toml --out runs/demo --vtk

validate: build
	$(RELEASE)/sph-validate $(VALIDATION_CASES) --runs runs/validation --summary reports/validation/summary.csv
	$(RELEASE)/jump-chart validation reports/validation/summary.csv -o reports/validation

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

clean:
	rm -rf runs reports/validation/*.svg
