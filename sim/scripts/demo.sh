#!/usr/bin/env bash
# make demo: write a recording with known truth, replay it through the on-board code without
# and with the true coefficient table, and report the camera attitude error of each.
set -euo pipefail
build=${1:-build/host}
out=${2:-build/demo}
bin="$build/bin"
mkdir -p "$out"

echo "== 1. Scenario: one orbit (5676 s), 3 heads at 10 Hz + GPS at 1 Hz, sinusoidal LFE in u"
echo "      head noise 1.5\" cross-boresight / 10\" roll (1 sigma); head outages force mode switches"
"$bin/lfe-sim" simple --out "$out/rec" --duration 5676 --seed 7 --noise-cross 1.5 --noise-roll 10 \
  --outage A:600:900 --outage B:1500:1700 --outage C:2500:2800 \
  --outage B:3600:3700 --outage C:3600:3700
"$bin/lfe-sim" simple --out "$out/rec-noiseless" --duration 5676 \
  --outage A:600:900 --outage B:1500:1700 --outage C:2500:2800 \
  --outage B:3600:3700 --outage C:3600:3700 2>/dev/null

run() {  # name dir table
  local name=$1 dir=$2 table=$3
  local args=(replay --quiet --telemetry "$dir/telemetry.bin" --mission "$dir/mission.json"
              --out "$out/$name.csv" --tm "$out/$name.tm.bin")
  [ -n "$table" ] && args+=(--table "$table")
  "$bin/lfe-sim" "${args[@]}" 2>"$out/$name.summary.txt"
  "$bin/lfe-sim" compare --truth "$dir/truth.csv" --replay "$out/$name.csv" --json >"$out/$name.error.json"
}

echo "== 2. Replay through the on-board code (hal CycleRunner + fsw Compensator)"
run noisy-without "$out/rec" ""
run noisy-with "$out/rec" "$out/rec/table-true.bin"
run noiseless-without "$out/rec-noiseless" ""
run noiseless-with "$out/rec-noiseless" "$out/rec-noiseless/table-true.bin"
echo "-- replay summary (noisy, with table):"
sed 's/^/   /' "$out/noisy-with.summary.txt"

echo "== 3. Camera attitude error against truth (arcsec; 1\" is about 2.4 m on the ground at 490 km)"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
rows = []
report = {}
for name in ["noiseless-without", "noiseless-with", "noisy-without", "noisy-with"]:
    e = json.load(open(f"{out}/{name}.error.json"))
    report[name] = e
    modes = " ".join(f"{m}={v:.3g}" for m, v in sorted(e.get("rms_by_mode_arcsec", {}).items()))
    print(f"   {name:18s} RMS {e['rms_arcsec']:10.3e}  max {e['max_arcsec']:10.3e}  epochs {e['valid']:6d}  by mode: {modes}")
json.dump({"foundation": report}, open(f"{out}/report.json", "w"), indent=2)
print(f"   written: {out}/report.json, replay CSVs, TM packet files, summaries")
PY
