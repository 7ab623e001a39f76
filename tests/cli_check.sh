#!/usr/bin/env bash
# CLI-001: --help on every tool and subcommand; clear errors on bad input.
set -uo pipefail
bin=$1; out=$2
mkdir -p "$out"
fail=0; n=0
check() {  # expect_rc description command...
  local want=$1; shift; local what=$1; shift
  n=$((n + 1))
  "$@" >"$out/stdout" 2>"$out/stderr"; local rc=$?
  if { [ "$want" = 0 ] && [ $rc -ne 0 ]; } || { [ "$want" != 0 ] && [ $rc -eq 0 ]; }; then
    echo "FAIL: $what (rc=$rc)"; cat "$out/stderr"; fail=$((fail + 1))
  fi
}
check 0 "lfe-sim --help" "$bin/lfe-sim" --help
check 0 "lfe-sim replay --help" "$bin/lfe-sim" replay --help
check 0 "lfe-sim simple --help" "$bin/lfe-sim" simple --help
check 0 "lfe-sim compare --help" "$bin/lfe-sim" compare --help
check 0 "lfe-bench --help" "$bin/lfe-bench" --help
check 1 "replay of a missing file" "$bin/lfe-sim" replay --telemetry /nonexistent --out "$out/x.csv"
grep -q "nonexistent" "$out/stderr" || { echo "FAIL: error does not name the missing file"; fail=$((fail + 1)); }
printf 'not a table' >"$out/bad-table.bin"
"$bin/lfe-sim" simple --out "$out/rec" --duration 5 2>/dev/null
check 1 "replay with a corrupt table" "$bin/lfe-sim" replay --telemetry "$out/rec/telemetry.bin" --table "$out/bad-table.bin" --out "$out/x.csv"
grep -q "rejected" "$out/stderr" || { echo "FAIL: corrupt table error does not say rejected"; fail=$((fail + 1)); }
check 1 "lfe-sim with no command" "$bin/lfe-sim"
echo "$((n - fail)) passed, $fail failed"
[ $fail -eq 0 ]
