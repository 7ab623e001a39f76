# Thin wrapper: the build is CMake (CMakePresets.json). Both targets install what they need.
.PHONY: all deps build test demo clean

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

demo: build
	@./sim/scripts/demo.sh $(BUILD_DIR) build/demo

clean:
	rm -rf build
