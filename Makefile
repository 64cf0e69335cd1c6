# The two commands of the README: `make reproduce` and `make test`.
# Both install what is missing (Debian packages, via apt-get), configure and build.

BUILD      ?= build
JOBS       ?= $(shell nproc)
DEB_PKGS   := cmake g++ make libeigen3-dev libceres-dev libfmt-dev libgtest-dev \
              libbenchmark-dev libcli11-dev libtomlplusplus-dev gnuplot-nox \
              libopenmpi-dev openmpi-bin pybind11-dev python3-dev python3-numpy python3-pytest \
              libpagmo-dev libnlopt-cxx-dev
SUDO       := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build test reproduce bench sanitize tune tune-spread dead-band clean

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
# objective, optimiser and budget, each search started from the one-plant gains), in each of
# the two dead-band regimes (issue 37): with the dead-band inverse (bench/configs/
# regime_with_inverse.toml) into bench/configs/population_tuned.toml, every program's default,
# and without it (regime_no_inverse.toml) into bench/configs/population_tuned_no_inverse.toml.
# Each file starts with its regime's [model] table, so the gains never run in the other regime
# by accident. Deterministic: a rerun writes the same bytes. The race
# (bench/include/hydroarc/bench/population/race.hpp, exact) drops only candidates CMA-ES
# cannot use, so the gains are those of every candidate run in full.
# Measured on 2 cores (2026-12-22, controllers/README.md "The seventh round"): 1235 s for the
# seven families in one regime; 2026-12-22, issue 37: 1354 s with the inverse, 1231 s without.
TUNE_PLANTS ?= 96
TUNE_SEED   ?= 101
TUNE_BUDGET ?= 112
TUNE_FAMILIES := arc arcpg pid ffpid esobs adrc pfpi
TUNE_REGIMES  ?= with_inverse no_inverse
TUNE_START  := --config bench/configs/one_plant.toml
tuned_file = bench/configs/population_tuned$(if $(filter with_inverse,$(1)),,_$(1)).toml
tune: build
	@for r in $(TUNE_REGIMES); do for c in $(TUNE_FAMILIES); do \
	  $(BUILD)/bin/hydroarc tune --controller $$c --population $(TUNE_PLANTS) --seed $(TUNE_SEED) \
	    --budget $(TUNE_BUDGET) $(TUNE_START) --config bench/configs/regime_$$r.toml --out results/tune/$$r/$$c || exit 1; \
	done; done
	@$(foreach r,$(TUNE_REGIMES),{ \
	   echo "# Population-tuned gains of every family, written by 'make tune' (do not edit by hand):"; \
	   echo "# hydroarc tune --controller NAME --population $(TUNE_PLANTS) --seed $(TUNE_SEED) --budget $(TUNE_BUDGET) $(TUNE_START) --config bench/configs/regime_$(r).toml"; \
	   echo "# for NAME in $(TUNE_FAMILIES); each section keeps its own run's header."; \
	   echo; cat bench/configs/regime_$(r).toml; \
	   for c in $(TUNE_FAMILIES); do echo; cat results/tune/$(r)/$$c/gains.toml || exit 1; done; } \
	   > $(call tuned_file,$(r)).partial && \
	 mv $(call tuned_file,$(r)).partial $(call tuned_file,$(r)) && echo "wrote $(call tuned_file,$(r))" || exit 1;)

# The tuning's own spread (not in CI), in the default regime (with the dead-band inverse): every
# family tuned with each optimiser seed of SPREAD_SEEDS (the first, 101, the shipped tuning's:
# make tune's results are taken as they are, the tuning being deterministic) on the same
# training plants, budget and objective; each seed's gains judged on the same SPREAD_PLANTS
# held-out plants of SPREAD_HELDOUT_SEED, which no tuning or design decision used. The summary,
# bench/configs/tuning_spread.csv, is what the report's ranking calls a tie by.
# Cost: about four times one regime of make tune (seed 101 is make tune's own) and five
# 500-plant sweeps, ~1 h 50 min on 2 cores.
# It runs a copy of the binary (results/tune-spread/hydroarc), so a rebuild meanwhile is safe.
SPREAD_SEEDS        ?= 101 202 303 404 505
SPREAD_PLANTS       ?= 500
SPREAD_HELDOUT_SEED ?= 2039
SPREAD_BIN          := results/tune-spread/hydroarc
tune-spread: build
	@mkdir -p results/tune-spread && cp $(BUILD)/bin/hydroarc $(SPREAD_BIN)
	@for s in $(SPREAD_SEEDS); do \
	  for c in $(TUNE_FAMILIES); do \
	    if [ $$s = $(TUNE_SEED) ] && [ -f results/tune/with_inverse/$$c/gains.toml ]; then \
	      mkdir -p results/tune-spread/$$s && rm -rf results/tune-spread/$$s/$$c && cp -r results/tune/with_inverse/$$c results/tune-spread/$$s/$$c; \
	    else \
	      $(SPREAD_BIN) tune --controller $$c --population $(TUNE_PLANTS) --seed $(TUNE_SEED) --optimiser-seed $$s \
	        --budget $(TUNE_BUDGET) $(TUNE_START) --config bench/configs/regime_with_inverse.toml --quiet \
	        --out results/tune-spread/$$s/$$c || exit 1; \
	    fi; \
	  done; \
	  cat bench/configs/regime_with_inverse.toml $(foreach c,$(TUNE_FAMILIES),results/tune-spread/$$s/$(c)/gains.toml) \
	    > results/tune-spread/$$s/gains.toml; \
	  $(SPREAD_BIN) sweep --plants $(SPREAD_PLANTS) --seed $(SPREAD_HELDOUT_SEED) \
	    --config results/tune-spread/$$s/gains.toml --out results/tune-spread/$$s/heldout || exit 1; \
	done
	python3 bench/scripts/tune_spread.py bench/configs/tuning_spread.csv \
	  $(foreach s,$(SPREAD_SEEDS),$(s)=results/tune-spread/$(s)/heldout)

# How much of each family's M is the spool's dead band (issue 37; not in CI, ~15 min on 2 cores):
# the gains of both regimes on DEADBAND_PLANTS held-out plants of DEADBAND_SEED (no tuning or
# design decision used it), on the shipped overlap range and on the 0.2-2 % of before issue 37,
# then bench/scripts/dead_band.py's table (controllers/README.md, "The identified inverse": seed
# 2045 for the shipped gains; 2041 and 2043 judged earlier ones and are spent);
# DEADBAND_REFERENCE=SWEEP_DIR marks failing counts above that sweep's 99 % bounds.
DEADBAND_PLANTS ?= 500
DEADBAND_SEED   ?= 2045
DEADBAND_OUT    := results/dead-band
dead-band: build
	@mkdir -p $(DEADBAND_OUT)
	@sed '/^\[plant.valve_imperfections.overlap\]/,/^source/{s/^min = .*/min = 0.002/;s/^max = .*/max = 0.02/}' \
	  bench/configs/sweep_ranges.toml > $(DEADBAND_OUT)/ranges_before_issue37.toml
	@for r in with_inverse no_inverse; do \
	  g=bench/configs/population_tuned$$( [ $$r = with_inverse ] || echo _$$r ).toml; \
	  $(BUILD)/bin/hydroarc sweep --plants $(DEADBAND_PLANTS) --seed $(DEADBAND_SEED) --config $$g \
	    --out $(DEADBAND_OUT)/$$r || exit 1; \
	  $(BUILD)/bin/hydroarc sweep --plants $(DEADBAND_PLANTS) --seed $(DEADBAND_SEED) --config $$g \
	    --ranges $(DEADBAND_OUT)/ranges_before_issue37.toml --out $(DEADBAND_OUT)/$${r}_range_before || exit 1; \
	done
	cd bench/scripts && python3 dead_band.py $(if $(DEADBAND_REFERENCE),--reference $(abspath $(DEADBAND_REFERENCE))) \
	  $(foreach r,with_inverse no_inverse,$(r)=../../$(DEADBAND_OUT)/$(r)) \
	  $(foreach r,with_inverse no_inverse,$(r)_0.2-2%=../../$(DEADBAND_OUT)/$(r)_range_before)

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
