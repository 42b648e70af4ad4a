# Thin entry points; the work is done by CMake (build) and build/bin/exo-pipeline (stages).
#   make pipeline [PROFILE=quick]   all stages of pipeline.yaml (default profile: paper)
#   make <stage>  [PROFILE=...]     that stage and what it needs
#   make test                       build + every CTest test
#   make test-sanitize              ASan + UBSan build in build-sanitize/ + its CTest tests (label sanitize_slow skipped)
#   make deps                       Debian packages + a Release build of Debian's Simbody source (EXO_SIMBODY=debian: skip)
#   make status / make dry-run      what would run, and why (read-only)
#   make verify   [PROFILE=...]     recompute each published run from its published policy and compare every number
#   make restore  [PROFILE=...]     put the published policy into the run folder (then `make pipeline` retrains nothing)
PROFILE ?=
BUILD_DIR ?= build
SANITIZE_DIR ?= build-sanitize
JOBS ?= $(shell nproc)
BIN := $(BUILD_DIR)/bin
PROFILE_ARG := $(if $(PROFILE),--profile $(PROFILE),)
STAGES := $(shell sed -n '/^stages:/,/^[^ \#]/s/^  \([a-z_][a-z0-9_]*\):.*/\1/p' pipeline.yaml 2>/dev/null)

.PHONY: all deps configure build pipeline test test-sanitize status dry-run verify restore clean $(STAGES)

all: build

deps:
	@scripts/install-deps
	@scripts/build-simbody-release

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DEXO_STRICT=ON

configure: $(BUILD_DIR)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The paper profile is the seed campaign: 11 runs of about 2 h each on 2 cores. Each publishes itself into
# reports/paper/seeds/ as it ends; a published run is restored, not retrained. Say so before it starts.
pipeline: build
	@if [ -z "$(PROFILE)" ] || [ "$(PROFILE)" = paper ]; then \
	  echo "make pipeline: the paper profile is a campaign of 11 training runs of about 2 h each on 2 cores;"; \
	  echo "  published runs (reports/paper/seeds/) are restored, not retrained; a stopped run resumes."; \
	  echo "  Where it stands: make status. To check the published runs without training: make verify"; \
	fi
	$(BIN)/exo-pipeline run $(PROFILE_ARG)

$(STAGES): build
	$(BIN)/exo-pipeline run $(PROFILE_ARG) --until $@

status: build
	$(BIN)/exo-pipeline status $(PROFILE_ARG)

dry-run: build
	$(BIN)/exo-pipeline run --dry-run $(PROFILE_ARG)

verify: build
	$(BIN)/exo-pipeline verify $(PROFILE_ARG)

restore: build
	$(BIN)/exo-pipeline restore $(PROFILE_ARG)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

$(SANITIZE_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEXO_STRICT=ON -DEXO_SANITIZE=ON

# Too slow for every CI run: the ASan + UBSan build of everything and its tests, less those labelled sanitize_slow.
test-sanitize: $(SANITIZE_DIR)/CMakeCache.txt
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && ctest --output-on-failure -j $(JOBS) -LE sanitize_slow

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR)
