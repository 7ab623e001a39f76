# Thin wrapper: the build is CMake (CMakePresets.json). Both targets install what they need.
.PHONY: all deps target-deps build test target-test demo clean

PRESET ?= host
BUILD_DIR := build/host

all: build

deps:
	@./toolchain/install-deps.sh

build: deps
	@cmake --preset $(PRESET) >/dev/null
	@cmake --build --preset $(PRESET)

test: build
	@./tests/run.sh $(BUILD_DIR)

target-deps:
	@./toolchain/install-target-deps.sh

# Flight targets under emulation: golden replay bit for bit on Cortex-M7 and PowerPC 750.
target-test: deps target-deps
	@./tests/targets/run.sh

demo: build
	@./sim/scripts/demo.sh $(BUILD_DIR) build/demo

clean:
	rm -rf build
