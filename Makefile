# The two commands of the README: `make reproduce` and `make test`.
# Both install what is missing (Debian packages, via apt-get), configure and build.

BUILD      ?= build
JOBS       ?= $(shell nproc)
DEB_PKGS   := cmake g++ make libeigen3-dev libceres-dev libfmt-dev libgtest-dev \
              libbenchmark-dev libcli11-dev libtomlplusplus-dev gnuplot-nox \
              libopenmpi-dev openmpi-bin pybind11-dev python3-dev python3-numpy python3-pytest \
              libpagmo-dev libnlopt-cxx-dev
SUDO       := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build test reproduce bench sanitize tune clean

all: build

# Install only what dpkg says is missing; a machine that has everything runs no apt-get.
deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	else echo "All build dependencies present."; fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

reproduce: build
	$(BUILD)/bin/hydroarc reproduce --out results --check

bench: build
	@mkdir -p results
	$(BUILD)/bin/hydroarc_benchmarks --benchmark_out=results/bench.json --benchmark_out_format=json

# The shipped population-tuned gains: every family by one procedure (the same training plants,
# objective, optimiser and budget), assembled into bench/configs/population_tuned.toml.
# Deterministic: a rerun writes the same bytes. Measured on 2 cores (sixth round, 2026-12-18):
# ARC 710 s beside a build (579 s lightly loaded, the session before), PID 440 s, FF-PID
# 405 s, ESO-BS 309 s, ADRC 310 s, PF-PI 372 s: 42 min for the six (DRC shares ARC's gains).
TUNE_PLANTS ?= 96
TUNE_SEED   ?= 101
TUNE_BUDGET ?= 112
TUNE_FAMILIES := arc pid ffpid esobs adrc pfpi
tune: build
	@for c in $(TUNE_FAMILIES); do \
	  $(BUILD)/bin/hydroarc tune --controller $$c --population $(TUNE_PLANTS) --seed $(TUNE_SEED) \
	    --budget $(TUNE_BUDGET) --out results/tune/$$c || exit 1; \
	done
	@{ echo "# Population-tuned gains of every family, written by 'make tune' (do not edit by hand):"; \
	   echo "# hydroarc tune --controller NAME --population $(TUNE_PLANTS) --seed $(TUNE_SEED) --budget $(TUNE_BUDGET)"; \
	   echo "# for NAME in $(TUNE_FAMILIES); each section keeps its own run's header."; \
	   for c in $(TUNE_FAMILIES); do echo; cat results/tune/$$c/gains.toml; done; } > bench/configs/population_tuned.toml.partial
	@mv bench/configs/population_tuned.toml.partial bench/configs/population_tuned.toml
	@echo "wrote bench/configs/population_tuned.toml"

# The unit tests under AddressSanitizer and UBSan, in a build tree of their own. Debug keeps
# every assertion (ours and Eigen's); -O1, as ASan's authors advise, makes it run in minutes.
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
	  -DHYDROARC_SANITIZE=ON -DHYDROARC_BENCHMARKS=OFF \
	  -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON  # OpenMPI's own allocations are not ours to report
	cmake --build build-asan -j $(JOBS)
	ctest --test-dir build-asan --output-on-failure -j $(JOBS) -LE study

clean:
	rm -rf $(BUILD) build-asan
