#!/usr/bin/env bash
# Packages of `make fuzz` (libFuzzer targets, preset fuzz) on Debian 12, beyond install-deps.sh:
#   clang-14            the compiler (libFuzzer needs clang: GCC 12 has no -fsanitize=fuzzer)
#   libclang-rt-14-dev  compiler-rt: libclang_rt.fuzzer / asan / ubsan for x86-64
#   llvm-14             llvm-symbolizer: sanitizer reports with file:line
set -euo pipefail
exec "$(dirname "$0")/apt-ensure.sh" clang-14 libclang-rt-14-dev llvm-14
