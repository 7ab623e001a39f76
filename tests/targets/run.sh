#!/usr/bin/env bash
# make target-test: the flight targets under emulation. For each target (cortex-m7 on
# qemu-system-arm mps2-an500, ppc750 on qemu-ppc):
#   1. CppUTest for the target, built from Debian's source package (toolchain/cpputest-for-target.sh)
#   2. lfe_fsw, lfe_hal, their CppUTest runners and the replay tool, cross-compiled (-O2) and the
#      runners run under qemu through CTest
#   3. the golden recording replayed on the emulated processor, CSV / TM stream / summary compared
#      bit for bit with the host's reviewed copies in tests/golden
#   4. budgets at -Os: text/data/bss, worst-case stack of the cycle and of table installation,
#      symbol audit (tests/targets/budgets.py)
#   5. the package: the target's build installed to a prefix (cmake --install), the outside project
#      examples/integrator configured against it with the target's toolchain file and built
#      (find_package(lfe), no flag of its own), run under qemu ("integrator: OK"), and the host
#      refused that prefix (docs/integrator-guide.md, PKG-007)
# and writes build/targets/report.json. Prints "N passed, M failed" (one check per step/target).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
out=build/targets
golden=tests/golden
mkdir -p "$out"
pass=0; fail=0
note() { if "$@"; then pass=$((pass + 1)); return 0; else fail=$((fail + 1)); return 1; fi; }
declare -A tests_ok golden_ok integrator_built integrator_ok
declare -A toolchain_of=([cortex-m7]=toolchain/cortex-m7.cmake [ppc750]=toolchain/ppc750-linux.cmake)

run_tests() {  # target dir
  local target=$1 dir=$2
  ctest --test-dir "$dir" --output-on-failure -V >"$dir/ctest.log" 2>&1
  local rc=$?
  grep -E '^[0-9]+: (OK \(|Errors \()' "$dir/ctest.log" | sed -E 's/^[0-9]+: /   /'
  grep -E '^[0-9]+% tests passed' "$dir/ctest.log" | sed 's/^/   /'
  return $rc
}

run_golden() {  # target dir
  local target=$1 dir=$2 res="$2/golden"
  mkdir -p "$res"
  local args=(replay --quiet --hex --telemetry "$golden/telemetry.bin" --table "$golden/table.bin"
              --mission "$golden/mission.json" --out "$res/replay.hex.csv" --tm "$res/tm.bin")
  if [ "$target" = cortex-m7 ]; then
    local semi="enable=on,target=native,arg=lfe-sim"
    for a in "${args[@]}"; do semi="$semi,arg=$a"; done
    timeout 600 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
      -semihosting-config "$semi" -kernel "$dir/bin/lfe-sim" 2>"$res/summary.txt"
  else
    timeout 600 qemu-ppc "$dir/bin/lfe-sim" "${args[@]}" 2>"$res/summary.txt"
  fi
  cmp -s "$res/replay.hex.csv" "$golden/replay.hex.csv" &&
    [ "$(sha256sum <"$res/tm.bin" | cut -d' ' -f1)" = "$(cut -d' ' -f1 "$golden/tm.sha256")" ] &&
    cmp -s "$res/summary.txt" "$golden/summary.txt"
}

build_integrator() {  # target dir: install, configure and build examples/integrator against the prefix
  local target=$1 dir=$2 prefix="$root/$out/$target-prefix" ex="$out/$target-integrator"
  local log="$out/$target-integrator.log"
  rm -rf "$prefix" "$ex"
  cmake --install "$dir" --prefix "$prefix" >"$log" 2>&1 &&
    cmake -S examples/integrator -B "$ex" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/${toolchain_of[$target]}" \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >>"$log" 2>&1 &&
    cmake --build "$ex" >>"$log" 2>&1 || { echo "   build FAILED (see $log)"; return 1; }
  echo "   built against $out/$target-prefix: $(file -b "$ex/integrator" | cut -d, -f1-2)"
}

run_integrator() {  # target: the example under qemu; semihosting drops the exit status, so the verdict line
  local ex="$out/$1-integrator"
  if [ "$1" = cortex-m7 ]; then
    timeout 300 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
      -semihosting-config enable=on,target=native,arg=integrator -kernel "$ex/integrator" >"$ex/run.txt" 2>&1
  else
    timeout 300 qemu-ppc "$ex/integrator" >"$ex/run.txt" 2>&1
  fi
  sed 's/^/   /' "$ex/run.txt"
  [ "$(tail -1 "$ex/run.txt")" = "integrator: OK" ]
}

refuses_host() {  # target: a host configure of the example against the target's prefix must fail
  local ex="$out/$1-integrator-host"
  rm -rf "$ex"
  if cmake -S examples/integrator -B "$ex" -DCMAKE_PREFIX_PATH="$root/$out/$1-prefix" >"$ex.log" 2>&1; then
    echo "   the host accepted the $1 prefix (see $ex.log)"; return 1
  fi
  rm -rf "$ex"
}

for target in cortex-m7 ppc750; do
  dir="$out/$target"
  cpputest="$out/cpputest/$target"
  echo "== $target"
  tests_ok[$target]=false; golden_ok[$target]=false; integrator_built[$target]=false; integrator_ok[$target]=false
  if ! toolchain/cpputest-for-target.sh "$target" "$root/$cpputest"; then
    echo "   CppUTest for $target: FAILED"; fail=$((fail + 1)); continue
  fi
  if ! { cmake --preset "$target" -DLFE_BUILD_TESTS=ON "-DLFE_CPPUTEST_PREFIX=$root/$cpputest" \
           >"$out/$target.configure.log" 2>&1 &&
         cmake --build "$dir" -j2 >"$out/$target.build.log" 2>&1; }; then
    echo "   build FAILED (see $out/$target.build.log)"; fail=$((fail + 1)); continue
  fi
  echo "-- CppUTest runners under qemu"
  note run_tests "$target" "$dir" && tests_ok[$target]=true || echo "   FAILED (see $dir/ctest.log)"
  echo "-- golden replay"
  if note run_golden "$target" "$dir"; then
    golden_ok[$target]=true; echo "   bit-identical to the host (CSV of doubles, TM stream, summary)"
  else
    echo "   DIFFERS from the host: see $dir/golden/"
  fi
  echo "-- budgets (-Os)"
  note python3 tests/targets/budgets.py --target "$target" --fail-on-budget --build-dir "$out/$target-budgets" \
    --out "$out/$target-budgets.json" >"$out/$target-budgets.txt" 2>&1 || echo "   budgets FAILED"
  sed 's/^/   /' "$out/$target-budgets.txt"
  echo "-- examples/integrator against the installed $target tree"
  if note build_integrator "$target" "$dir"; then
    integrator_built[$target]=true
    note run_integrator "$target" && integrator_ok[$target]=true || echo "   run under qemu FAILED"
    note refuses_host "$target" && echo "   a host configure refuses the $target prefix"
  fi
done

python3 - "$out" "${tests_ok[cortex-m7]}" "${golden_ok[cortex-m7]}" "${integrator_built[cortex-m7]}" "${integrator_ok[cortex-m7]}" \
  "${tests_ok[ppc750]}" "${golden_ok[ppc750]}" "${integrator_built[ppc750]}" "${integrator_ok[ppc750]}" <<'PY'
import json, os, sys
out = sys.argv[1]
flags = {"cortex-m7": sys.argv[2:6], "ppc750": sys.argv[6:10]}
report = {}
for target, (tests, golden, integrator_built, integrator_ok) in flags.items():
    b = {}
    p = os.path.join(out, f"{target}-budgets.json")
    if os.path.exists(p):
        b = json.load(open(p))
    entry = {k: b.get(k) for k in ["text_bytes", "data_bytes", "bss_bytes", "stack_bytes_cycle",
                                   "stack_bytes_table", "audit_clean", "compensator_bytes", "runner_bytes"]}
    entry["tests_passed"] = tests == "true"
    entry["golden_bitexact"] = golden == "true"
    entry["integrator_example_built"] = integrator_built == "true"  # against the installed tree
    entry["integrator_example_ok"] = integrator_ok == "true"        # run under qemu
    entry["optimisation"] = "-Os for sizes, stack and audit; -O2 for tests and golden replay"
    entry["stack_details"] = b.get("stack_details")  # recursion, dynamic frames, unknown callees
    entry["needs_from_outside"] = b.get("needs_from_outside")
    entry["details"] = os.path.basename(p)
    report[target] = entry
json.dump(report, open(os.path.join(out, "report.json"), "w"), indent=2)
print(json.dumps(report, indent=2))
PY
echo "written: $out/report.json"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
