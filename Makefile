# Thin wrapper around CMake. Each target installs what is missing first
# (tools/install-deps.sh reads the one list, tools/debian-packages.txt).
BUILD ?= build
ASAN_BUILD ?= build-asan
JOBS ?= $(shell nproc)
DEMO ?= scenarios/takeoff_hover_land.yaml

.PHONY: all deps configure build demo check test asan bench clean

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
# unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
check: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory asan

asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DQUADSIM_SANITIZE=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) -L unit

bench: build
	$(BUILD)/bench/quadsim_bench

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
