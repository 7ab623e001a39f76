#!/usr/bin/env bash
# Packages of `make coverage` (preset coverage) on Debian 12, beyond install-deps.sh:
#   gcovr   line/branch summary (JSON) and HTML report from GCC's --coverage data (gcov is GCC's)
# `make asan-test` needs nothing more: GCC 12's libasan8 / libubsan1 come with build-essential.
set -euo pipefail
exec "$(dirname "$0")/apt-ensure.sh" gcovr
