# freefloat — every target sets itself up from nothing: a fresh clone needs only Rust,
# Python 3.11, pip and maturin on the machine.
#   make demo   venv + build + install + the main job on shipped data
#   make test   venv + build + install (with test extras) + cargo test + pytest
#   make bench  venv + build + criterion benches + planner/dynamics benchmarks (never in CI)

PYTHON  ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
DEMO_OUT ?= out/demo
export CARGO_TERM_COLOR ?= never

.PHONY: demo test bench lint build build-test clean

$(BIN)/maturin:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet "maturin>=1.7,<2"

# Release build: the planners and the dynamics are only representative when optimized.
build: $(BIN)/maturin
	$(BIN)/maturin develop --release --quiet

build-test: $(BIN)/maturin
	$(BIN)/maturin develop --release --quiet --extras test

# The main job: plan the paper's capture (Fig. 23) and write trajectory, summary and figures.
demo: build
	$(BIN)/freefloat plan scenarios/paper_capture.toml --out $(DEMO_OUT)

test: build-test
	cargo test --release --workspace --exclude freefloat-py
	$(BIN)/python -m pytest

# build-test: the dynamics benchmark times Pinocchio (the `pin` test extra) beside freefloat.
bench: build-test
	cargo bench -p freefloat
	$(BIN)/freefloat bench dynamics
	$(BIN)/freefloat bench planners scenarios/paper_2d.toml --runs 100 --time-limit 1.0 --out out/bench/planners

lint: build-test
	cargo fmt --all --check
	cargo clippy --workspace --all-targets --release -- -D warnings

clean:
	rm -rf $(VENV) target out
