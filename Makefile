# freefloat — every target sets itself up from nothing: a fresh clone needs only Rust,
# Python 3.11, pip and maturin on the machine.
#   make demo   venv + build + install + the main job on shipped data
#   make test   venv + build + install (with test extras) + cargo test + pytest
#   make bench  venv + build + criterion benches + planner/dynamics benchmarks (never in CI)

PYTHON  ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
DEMO_OUT ?= out/demo
# Run apt-get as root directly, else through sudo (the CI machine runs as root).
SUDO    := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
export CARGO_TERM_COLOR ?= never

.PHONY: demo test bench lint build build-test chromium clean fuzz

$(BIN)/maturin:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet "maturin>=1.7,<2"

# Release build: the planners and the dynamics are only representative when optimized.
build: $(BIN)/maturin
	$(BIN)/maturin develop --release --quiet

build-test: $(BIN)/maturin
	$(BIN)/maturin develop --release --quiet --extras test

# The main job: plan the paper's capture with every variant (unoptimized, resolved rate,
# multi-layer) into a fresh folder; prints the metrics table and the path of report.html.
demo: build
	rm -rf $(DEMO_OUT)
	$(BIN)/freefloat compare scenarios/paper_capture.toml --out $(DEMO_OUT)

# tests/test_compare_report.py renders report.html in headless Chromium (Debian's `chromium`).
chromium:
	command -v chromium >/dev/null || ($(SUDO) apt-get update && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends chromium)

test: build-test chromium
	cargo test --release --workspace --exclude freefloat-py
	$(BIN)/python -m pytest

# build-test: the dynamics benchmark times Pinocchio (the `pin` test extra) beside freefloat.
bench: build-test
	cargo bench -p freefloat
	$(BIN)/freefloat bench dynamics
	$(BIN)/freefloat bench planners scenarios/paper_2d.toml --runs 100 --time-limit 1.0 --out out/bench/planners
	$(BIN)/python benches/compare_seeds.py 6

lint: build-test
	cargo fmt --all --check
	cargo clippy --workspace --all-targets --release -- -D warnings

clean:
	rm -rf $(VENV) target out

# The long fuzz run (random seeds, FUZZ_EXAMPLES examples per property; counts in
# docs/reliability.md). `make test` runs the same properties, bounded and derandomized.
FUZZ_EXAMPLES ?= 3000
fuzz: build-test
	FREEFLOAT_FUZZ_PROFILE=long FREEFLOAT_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(BIN)/python -m pytest tests/test_fuzz.py -q --hypothesis-show-statistics
