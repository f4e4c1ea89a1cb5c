# Float Station: `make run` (station on the simulated float at http://127.0.0.1:8000) and
# `make test` (everything). Both install what they need: system packages via apt when missing,
# the Python venv in .venv, the dashboard's npm packages, and the CMake build in build/.
SHELL := /bin/bash
.DEFAULT_GOAL := run

VENV   := .venv
PY     := $(VENV)/bin/python
BUILD  := build
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT    := DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get
NINJA  := $(shell command -v ninja >/dev/null 2>&1 && echo "-G Ninja")
JOBS   ?= 2
# pytest on PYTEST_WORKERS processes (pytest-xdist), whole files each: most tests wait on float-sim,
# a station or Chromium rather than on the CPU, so three workers on two cores finish in less than half
# the time of one (docs/testing.md). PYTEST_WORKERS=0 runs them in this process.
PYTEST_WORKERS ?= 3

CXX_SOURCES = $(shell git ls-files -co --exclude-standard 'firmware/*.h' 'firmware/*.cpp' 'bench/*.h' 'bench/*.cpp' 2>/dev/null)
PY_PATHS    = server tests tools bench

.PHONY: run serve screenshots setup system-deps venv web-deps build test check test-cpp test-py lint format \
        test-web bench bench-control bench-hil bench-station bench-watchers bench-stop bench-sim bench-fit faults fuzz \
        chromium clean contract

## ---- setup ---------------------------------------------------------------------------------
# Debian packages the host build needs; installed only when missing.
system-deps:
	@missing=""; \
	[ -f /usr/include/gtest/gtest.h ] || missing="$$missing libgtest-dev"; \
	[ -f /usr/include/nlohmann/json.hpp ] || missing="$$missing nlohmann-json3-dev"; \
	command -v cmake >/dev/null || missing="$$missing cmake"; \
	command -v ninja >/dev/null || missing="$$missing ninja-build"; \
	command -v clang++ >/dev/null || missing="$$missing clang"; \
	ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1 || missing="$$missing libclang-rt-dev"; \
	if [ -n "$$missing" ]; then echo "installing:$$missing"; $(APT) update -qq && $(APT) install -y -qq $$missing; fi

$(VENV)/.installed: pyproject.toml
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e '.[dev]'
	touch $@

venv: $(VENV)/.installed

web/node_modules/.installed: web/package.json web/package-lock.json
	npm ci --prefix web --no-audit --no-fund --loglevel=error
	touch $@

web-deps: web/node_modules/.installed

build: system-deps
	cmake -S . -B $(BUILD) $(NINJA) -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD) -j$(JOBS)

setup: system-deps venv web-deps build

# Debian's Chromium for the browser tests (Playwright drives it; no browser download).
chromium:
	@command -v chromium >/dev/null || { echo "installing chromium"; $(APT) update -qq && $(APT) install -y -qq chromium; }

## ---- run -------------------------------------------------------------------------------------
run: setup
	$(VENV)/bin/float-station serve

serve: run

# The README's deck routine flown on float-sim in headless Chromium: docs/img/*.png (committed).
screenshots: setup chromium
	$(PY) tools/screenshots.py

## ---- test ------------------------------------------------------------------------------------
test: setup chromium lint test-cpp test-web test-py

test-cpp: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The edit loop (docs/testing.md): lint, the C++ suites (not the layering probes, fuzz passes or the
# control bench's slice), the dashboard's pure modules, and the Python tests marked `unit` (no
# float-sim, browser or running station). `make test` runs everything.
UNIT_PY = tests/station tests/docs tests/fit tests/container
check: lint build web-deps
	ctest --test-dir $(BUILD) -j$(JOBS) -E '^(layering|fuzz|control_bench)\.' --output-on-failure
	npm --prefix web test --silent
	$(VENV)/bin/pytest -q -n $(PYTEST_WORKERS) --dist loadfile -m unit $(UNIT_PY)

# The dashboard's pure modules (store, mission model, wire client...) under Node's test runner.
test-web: web-deps
	npm --prefix web test --silent

test-py: venv web-deps build chromium
	$(VENV)/bin/pytest -q -n $(PYTEST_WORKERS) --dist loadfile --no-loadscope-reorder --durations=15

# The contract's generated copies (C++, Python, JS) from contract/float_contract.json.
contract:
	python3 tools/contract/gen.py

lint: venv web-deps
	@# Every generated copy of the contract is what the JSON says (else: make contract).
	python3 tools/contract/gen.py --check
	npm --prefix web run lint --silent
	npm --prefix web run typecheck --silent
	$(VENV)/bin/ruff check $(PY_PATHS)
	$(VENV)/bin/ruff format --check $(PY_PATHS)
	$(VENV)/bin/mypy server/float_station
	$(VENV)/bin/clang-format --dry-run --Werror $(CXX_SOURCES)
	@# The portable core never includes a board header (the board adapters are firmware/lib/esp32*).
	@if grep -rlE '#include\s*[<"]Arduino\.h' firmware/lib --include='*.h' --include='*.cpp' | grep -vE '^firmware/lib/esp32(_[a-z]+)?/'; then \
	  echo "error: Arduino.h included outside firmware/lib/esp32*"; exit 1; fi

format: venv
	$(VENV)/bin/ruff format $(PY_PATHS)
	$(VENV)/bin/ruff check --fix $(PY_PATHS)
	$(VENV)/bin/clang-format -i $(CXX_SOURCES)

## ---- benchmarks (tables on stdout, JSON in bench/out/) ---------------------------------------
bench: bench-sim bench-station bench-control bench-hil bench-fit bench-api bench-stop

bench-control: build
	mkdir -p bench/out
	$(BUILD)/bench/control/control_bench --floats 300 --out bench/out/control.json

# HIL tick cost of float-sim's plant run on ESPA: host timing, instruction count, ESP32 bound.
bench-hil: build
	mkdir -p bench/out
	$(BUILD)/bench/hil/hil_bench bench/out/hil.json

bench-station: setup
	mkdir -p bench/out
	$(PY) bench/station_bench.py --json bench/out/station.json

# The operator's command latency with and without a watcher flood from this machine's LAN address.
bench-watchers: setup
	mkdir -p bench/out
	$(PY) bench/watcher_flood.py --json bench/out/watcher_flood.json

# The OpenAPI document against what every route does: schemathesis --checks all, 25 examples per
# operation, on `float-station serve` with its embedded float-sim (a short seeded run is in make test).
.PHONY: bench-api
bench-api: setup
	mkdir -p bench/out
	$(PY) bench/api_check.py --examples 25 --json bench/out/api_check.json

# The operator's STOP latency under watchers' replays, fits, a paced download and all three (issue 22).
bench-stop: setup
	mkdir -p bench/out
	$(PY) bench/stop_first.py --json bench/out/stop_first.json

bench-sim: build
	mkdir -p bench/out
	$(PY) bench/sim_bench.py --json bench/out/sim.json

# Replay start-up in Chromium of a stored 5-minute mission (flown at real pace first, ~6 min).
.PHONY: bench-replay
bench-replay: setup chromium
	mkdir -p bench/out
	$(PY) bench/replay_bench.py --json bench/out/replay.json

# The fit on 50 hidden floats (bench-control's population): fitted vs true neutral point, authority
# and drag, the twin against a held-out mission, the MATE mission with the tuned controller.
bench-fit: build venv
	mkdir -p bench/out
	$(PY) bench/fit/fit_bench.py --floats 50 --json bench/out/fit.json

# The fault matrix: link loss, bursts, serial and ESPA faults -> table + bench/out/faults.json
# (a shortened run is part of `make test` through tests/faults).
faults: build venv
	mkdir -p bench/out
	$(PY) bench/faults.py --json bench/out/faults.json

# libFuzzer, 1e6 executions per target (a short seeded pass of each runs in `make test`).
fuzz: build
	mkdir -p bench/out
	firmware/fuzz/run_fuzz.sh $(BUILD) 1000000 bench/out/fuzz.json

## ---- container (not part of `make test`) ---------------------------------------------------
.PHONY: docker-deps docker-check
# Debian's docker.io (dockerd + a client with BuildKit built in), compose and debootstrap.
DOCKER ?= /usr/bin/docker
# An extra CA bundle for pip/npm inside the build, as an optional build secret: the one this host's
# pip/npm/requests trust when set (behind a TLS-intercepting proxy); `make docker-check DOCKER_CA=`
# builds without one.
DOCKER_CA ?= $(firstword $(foreach f,$(SSL_CERT_FILE) $(REQUESTS_CA_BUNDLE) $(PIP_CERT) $(NODE_EXTRA_CA_CERTS),$(wildcard $(f))))

docker-deps:
	@missing=""; \
	{ command -v dockerd >/dev/null && [ -x $(DOCKER) ]; } || missing="$$missing docker.io"; \
	$(DOCKER) compose version >/dev/null 2>&1 || command -v docker-compose >/dev/null || missing="$$missing docker-compose"; \
	command -v debootstrap >/dev/null || missing="$$missing debootstrap"; \
	if [ -n "$$missing" ]; then echo "installing:$$missing"; $(APT) update -qq && $(APT) install -y -qq $$missing; fi

# Base image from Debian packages (once), the image, `docker compose up station`, then inside the
# container a whole mission: GO, download, CSV, the replay, judges' and dashboard pages, a fit.
docker-check: docker-deps
	DOCKER=$(DOCKER) DOCKER_CA=$(DOCKER_CA) tools/docker/check.sh

clean:
	rm -rf $(BUILD) bench/out artifacts
