#!/usr/bin/env bash
# Packages of `make static-analysis` (tests/static_analysis.sh) on Debian 12, beyond install-deps.sh:
#   cppcheck        2.10: warning/style/performance/portability checks and the MISRA addon (misra.py)
#   clang-tidy-14   the .clang-tidy checks over the compile database (build/host)
#   python3         cppcheck's addons are Python scripts
set -euo pipefail
exec "$(dirname "$0")/apt-ensure.sh" cppcheck clang-tidy-14 python3
