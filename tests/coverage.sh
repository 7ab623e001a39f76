#!/usr/bin/env bash
# coverage.sh BUILD_DIR: line and branch coverage of fsw/ and hal/ (hal/host included; tests/,
# ground/, sim/ and third-party headers excluded) over the whole test suite, from a GCC --coverage -O0
# build (preset coverage). Writes BUILD_DIR/summary.json (gcovr's JSON summary: line_percent,
# branch_percent, per file), BUILD_DIR/index.html (+ one page per file), BUILD_DIR/coverage.txt.
# What is counted: the objects of the libraries (lfe_fsw, lfe_hal, lfe_hal_host), i.e. the code
# as built for flight, run by every test. An inline function of an fsw/ header counts where a
# library instantiates it. Copies of the same inline functions compiled into test or tool objects
# are left out of the main figure: gcovr 5.2 adds their branches up per object (a branch of
# rotation.hpp appears once per test file that includes it) instead of merging them, so they
# would count one source branch many times. For comparison, BUILD_DIR/summary-all-objects.json
# counts every object (lines merge correctly there; branches are the inflated count).
# Branches: gcovr --exclude-throw-branches (the exception edges GCC adds to every call that may
# throw: host code only, fsw/ and the on-board hal/ are -fno-exceptions) and
# --exclude-unreachable-branches (branches GCC attributes to lines without code, e.g. a closing
# brace). Method and measured figures: docs/design/verification.md.
set -uo pipefail
build=$1
root=$(cd "$(dirname "$0")/.." && pwd)
find "$build" -name '*.gcda' -delete
# audit.symbols checks the Release libraries for foreign symbols; instrumented ones carry gcov's.
"$root/tests/run.sh" "$build" -E '^audit\.symbols$'
rc=$?
if [ $rc -ne 0 ]; then
  echo "make coverage: tests failed, no report" >&2
  exit $rc
fi
rm -f "$build"/index*.html
common=(--root "$root" --object-directory "$build" --filter "$root/fsw/" --filter "$root/hal/"
        --exclude-throw-branches --exclude-unreachable-branches)
gcovr "${common[@]}" --json-summary-pretty --json-summary "$build/summary.json" \
  --html-details "$build/index.html" --html-title "LFE compensator: fsw/ + hal/" \
  --txt "$build/coverage.txt" --print-summary \
  "$build/fsw" "$build/hal"
gcovr "${common[@]}" --json-summary-pretty --json-summary "$build/summary-all-objects.json" \
  --exclude-directories "$build/CMakeFiles" "$build" >/dev/null
python3 - "$build/summary.json" "$build/summary-all-objects.json" <<'PY'
import json, sys
for path, what in ((sys.argv[1], "library objects"), (sys.argv[2], "all objects")):
    s = json.load(open(path))
    print(f"make coverage: fsw/ + hal/ ({what}) lines {s['line_percent']}% "
          f"({s['line_covered']}/{s['line_total']}), branches {s['branch_percent']}% "
          f"({s['branch_covered']}/{s['branch_total']}); {path}")
# VER-004: the library objects' coverage floors.
s = json.load(open(sys.argv[1]))
lines = 100.0 * s["line_covered"] / max(s["line_total"], 1)
branches = 100.0 * s["branch_covered"] / max(s["branch_total"], 1)
ok = lines >= 95.0 and branches >= 90.0
print(f"make coverage: VER-004 (lines >= 95 %, branches >= 90 %): {'met' if ok else 'NOT MET'}")
sys.exit(0 if ok else 1)
PY
