#!/usr/bin/env bash
# make target-test: builds the on-board libraries and the replay tool for each flight target,
# replays the golden recording on the emulated processor and compares its outputs bit for bit
# with the host's reviewed copies (tests/golden: CSV of doubles as hex, TM stream hash, summary).
# Writes build/targets/report.json (sizes of lfe_fsw + lfe_hal, golden result per target).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
golden=tests/golden
out=build/targets
mkdir -p "$out"
pass=0; fail=0
json="{"
run_target() {  # name size-tool emulator-command-prefix...
  local name=$1 size=$2; shift 2
  local dir="$out/$name" res="$out/$name/golden"
  echo "== $name"
  if ! { cmake --preset "$name" >"$out/$name.configure.log" 2>&1 && cmake --build --preset "$name" >"$out/$name.build.log" 2>&1; }; then
    echo "   build FAILED (see $out/$name.build.log)"; fail=$((fail + 1)); return
  fi
  mkdir -p "$res"
  local args=(replay --quiet --hex --telemetry "$golden/telemetry.bin" --table "$golden/table.bin"
              --mission "$golden/mission.json" --out "$res/replay.hex.csv" --tm "$res/tm.bin")
  local ok=true
  if [ "$name" = cortex-m7 ]; then
    local semi="enable=on,target=native,arg=lfe-sim"
    for a in "${args[@]}"; do semi="$semi,arg=$a"; done
    timeout 600 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
      -semihosting-config "$semi" -kernel "$dir/bin/lfe-sim" 2>"$res/summary.txt" || ok=false
  else
    timeout 600 "$@" "$dir/bin/lfe-sim" "${args[@]}" 2>"$res/summary.txt" || ok=false
  fi
  cmp -s "$res/replay.hex.csv" "$golden/replay.hex.csv" || ok=false
  [ "$(sha256sum <"$res/tm.bin" 2>/dev/null | cut -d' ' -f1)" = "$(cut -d' ' -f1 "$golden/tm.sha256")" ] || ok=false
  cmp -s "$res/summary.txt" "$golden/summary.txt" || ok=false
  read -r text data bss < <("$size" -t "$dir/lib/liblfe_fsw.a" "$dir/lib/liblfe_hal.a" | tail -1 | awk '{print $1, $2, $3}')
  if $ok; then
    echo "   golden replay bit-identical to the host (CSV, TM stream, summary)"; pass=$((pass + 1))
  else
    echo "   golden replay DIFFERS from the host: see $res/"; fail=$((fail + 1))
  fi
  echo "   lfe_fsw + lfe_hal (-O2): text $text, data $data, bss $bss bytes"
  [ "$json" != "{" ] && json="$json,"
  json="$json\"$name\": {\"text_bytes\": $text, \"data_bytes\": $data, \"bss_bytes\": $bss, \"golden_bitexact\": $ok}"
}
run_target cortex-m7 arm-none-eabi-size
run_target ppc750 powerpc-linux-gnu-size qemu-ppc
echo "$json}" | python3 -m json.tool >"$out/report.json"
echo "written: $out/report.json"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
