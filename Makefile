# Thin wrapper around CMake. Each target installs what is missing first
# (tools/install-deps.sh reads the one list, tools/debian-packages.txt).
BUILD ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
# Seconds each fuzz target runs: `make fuzz` (docs/fuzzing.md); `make check` runs 4 each.
FUZZ_SECONDS ?= 60
CHECK_FUZZ_SECONDS ?= 4
JOBS ?= $(shell nproc)
DEMO ?= scenarios/takeoff_hover_land.yaml

.PHONY: all deps configure build demo check test asan fuzz fuzz-build bench clean

all: build

deps:
	@tools/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job: a scripted flight, outputs in runs/<scenario name>/.
demo: build
	$(BUILD)/app/quadsim run $(DEMO)

# Every test: unit tests and every scenario file (release build), then the
# unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer, then each fuzz
# target for CHECK_FUZZ_SECONDS (a defect fails the check, naming the input).
check: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory asan
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=$(CHECK_FUZZ_SECONDS)

asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DQUADSIM_SANITIZE=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) -L unit

# libFuzzer targets (clang, ASan + UBSan) in their own build folder, then each target for
# FUZZ_SECONDS with the corpora of fuzz/; crashes in $(FUZZ_BUILD)/crashes/<target>/.
fuzz-build: deps
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release -DQUADSIM_FUZZ=ON >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_all

fuzz: fuzz-build
	FUZZ_SECONDS=$(FUZZ_SECONDS) tools/fuzz.sh $(FUZZ_BUILD)

bench: build
	$(BUILD)/bench/quadsim_bench

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
