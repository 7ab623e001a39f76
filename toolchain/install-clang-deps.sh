#!/usr/bin/env bash
# The second host compiler for make clang-test (Debian's clang-14; it builds against the system's
# libstdc++, CppUTest and the other -dev packages that install-deps.sh installs).
set -euo pipefail
exec "$(dirname "$0")/apt-ensure.sh" clang-14
