# Thin entry points; the work is done by CMake (build) and build/bin/exo-pipeline (stages).
#   make pipeline [PROFILE=quick]   all stages of pipeline.yaml (default profile: paper)
#   make <stage>  [PROFILE=...]     that stage and what it needs
#   make test                       build + every CTest test
#   make deps                       Debian packages + a Release build of Debian's Simbody source (EXO_SIMBODY=debian: skip)
#   make status / make dry-run      what would run, and why
PROFILE ?=
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
BIN := $(BUILD_DIR)/bin
PROFILE_ARG := $(if $(PROFILE),--profile $(PROFILE),)
STAGES := $(shell sed -n '/^stages:/,/^[^ \#]/s/^  \([a-z_][a-z0-9_]*\):.*/\1/p' pipeline.yaml 2>/dev/null)

.PHONY: all deps configure build pipeline test status dry-run clean $(STAGES)

all: build

deps:
	@scripts/install-deps
	@scripts/build-simbody-release

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DEXO_STRICT=ON

configure: $(BUILD_DIR)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

pipeline: build
	$(BIN)/exo-pipeline run $(PROFILE_ARG)

$(STAGES): build
	$(BIN)/exo-pipeline run $(PROFILE_ARG) --until $@

status: build
	$(BIN)/exo-pipeline status $(PROFILE_ARG)

dry-run: build
	$(BIN)/exo-pipeline run --dry-run $(PROFILE_ARG)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD_DIR)
