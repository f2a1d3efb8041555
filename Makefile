# freefloat — every target sets itself up from nothing: a fresh clone needs only Rust,
# Python 3.11, pip and maturin on the machine.
#   make demo   venv + build + install + the main job on shipped data
#   make test   venv + build + install (with test extras) + cargo test + pytest
#   make bench  venv + build + criterion benches + planner/dynamics benchmarks (never in CI)
#   make ompl-peer  Debian's libompl-dev + the OMPL peer of `freefloat bench planners --peers ompl`

PYTHON  ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
DEMO_OUT ?= out/demo
# Run apt-get as root directly, else through sudo (the CI machine runs as root).
SUDO    := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
export CARGO_TERM_COLOR ?= never

.PHONY: demo test bench lint build build-test chromium ompl-peer clean fuzz

$(BIN)/maturin:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet "maturin>=1.7,<2"

# Release build: the planners and the dynamics are only representative when optimized. Not
# --quiet: the first build compiles the core for minutes, and `make demo` shows its progress.
build: $(BIN)/maturin
	$(BIN)/maturin develop --release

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

# pytest on every core (pytest-xdist), a test file per worker so that a file's module-scoped
# plans are made once; CI has 2 cores and a 15-minute budget for the whole of `make test`.
test: build-test chromium
	cargo test --release --workspace --exclude freefloat-py
	$(BIN)/python -m pytest -n auto --dist loadfile

# build-test: the dynamics benchmark times Pinocchio (the `pin` test extra) beside freefloat.
bench: build-test ompl-peer
	cargo bench -p freefloat
	$(BIN)/freefloat bench dynamics
	$(BIN)/freefloat bench planners scenarios/paper_2d.toml --runs 100 --time-limit 1.0 --out out/bench/planners
	for s in paper_2d narrow_passage cluttered; do \
	  $(BIN)/freefloat bench planners scenarios/$$s.toml --peers ompl --runs 20 --time-limit 0.5 --max-iterations 5000 --no-figures --out out/bench/peers/$$s || exit 1; done
	$(BIN)/python benches/compare_seeds.py 6

# The OMPL peer (benches/ompl_peer/): a C++ program built against Debian's OMPL, never part of
# `make test` (benchmarks do not run in CI).
OMPL_PEER := benches/ompl_peer/build/ompl_peer
ompl-peer: $(OMPL_PEER)

$(OMPL_PEER): benches/ompl_peer/ompl_peer.cpp benches/ompl_peer/world.cpp benches/ompl_peer/world.hpp
	dpkg -s libompl-dev >/dev/null 2>&1 || ($(SUDO) apt-get update && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends libompl-dev g++ pkg-config)
	mkdir -p $(dir $@)
	g++ -O2 $$(pkg-config --cflags ompl) -std=c++17 -Wall -Wextra benches/ompl_peer/world.cpp benches/ompl_peer/ompl_peer.cpp -lompl -Wl,-z,now -o $@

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
