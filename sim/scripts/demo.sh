#!/usr/bin/env bash
# make demo: the internal-datum calibration chain end to end on the bundled paper-like scenario.
#   generate (4 days) -> detect (days 1-3) -> fit-internal (days 1-3) -> table build
#   -> replay of the held-out day 4 through the on-board code without and with the table
#   -> report: every mode's datum against the reference datum (truth), mode-switch jumps, the
#      board's reference-datum attitude against truth.
#   -> external datum (docs/design/external-fit.md): the held-out day's calibration-field passes
#      inverted to camera attitudes, the series reference -> camera against the board's
#      reference-datum attitude (replay with the internal table) and against the truth.
# Writes build/demo/report.json and the plots into build/demo/.
set -euo pipefail
build=${1:-build/host}
out=${2:-build/demo}
scenario=${3:-sim/scenarios/paper-like.json}
bin="$build/bin"
rm -rf "$out"  # only this run's products in the demo directory
mkdir -p "$out"
gen="$out/scenario"
fit_days=(1 2 3)
held_out=4
tel() { for d in "$@"; do printf -- '--telemetry\n%s/telemetry/day-%02d.bin\n' "$gen" "$d"; done; }
mapfile -t fit_tel < <(tel "${fit_days[@]}")
day_tel=$(printf '%s/telemetry/day-%02d.bin' "$gen" "$held_out")
day_truth=$(printf '%s/truth/day-%02d.csv' "$gen" "$held_out")
t0=$(python3 -c "import json; print(int(json.load(open('$scenario')).get('start_gps_s', 1400000000)))")

echo "== 1. lfe-sim generate: $scenario (4 days, 3 heads at 4 Hz + GPS at 1 Hz, ERFA frames, blinding, side swing)"
"$bin/lfe-sim" generate --scenario "$scenario" --out "$gen" --quiet | sed 's/^/   /'

echo "== 2. lfe-ground detect: inter-boresight angle change of each pair, days ${fit_days[*]}"
"$bin/lfe-ground" detect "${fit_tel[@]}" --mission "$gen/mission.json" --out "$out/detect" | sed 's/^/   /'

echo "== 3. lfe-ground fit-internal: datum conversion series of every mode, days ${fit_days[*]}"
"$bin/lfe-ground" fit-internal "${fit_tel[@]}" --mission "$gen/mission.json" --out "$out/model-internal.json" \
  --plots "$out/fit" --report "$out/fit-report.json" | sed 's/^/   /'

echo "== 4. lfe-ground table build: the internal model into a coefficient table image"
"$bin/lfe-ground" table build --internal "$out/model-internal.json" --table-id 1 --valid-from "$t0" \
  --valid-until $((t0 + 40 * 86400)) --created "$t0" --out "$out/table-internal.bin" | sed 's/^/   /'

echo "== 5. lfe-sim replay of held-out day $held_out through the on-board code, without and with the table"
for name in without with; do
  args=(replay --quiet --telemetry "$day_tel" --mission "$gen/mission.json" --out "$out/replay-$name.csv")
  [ "$name" = with ] && args+=(--table "$out/table-internal.bin")
  "$bin/lfe-sim" "${args[@]}" 2>"$out/replay-$name.summary.txt"
  "$bin/lfe-sim" compare --reference --truth "$day_truth" --replay "$out/replay-$name.csv" --json >"$out/replay-$name.error.json"
done
sed 's/^/   /' "$out/replay-with.summary.txt"

echo "== 6. Held-out day $held_out against truth: every mode's datum vs the reference datum, mode-switch jumps"
"$bin/lfe-ground" evaluate-internal --truth "$day_truth" --model "$out/model-internal.json" \
  >"$out/internal-eval.json" 2> >(sed 's/^/   /' >&2)
wait

echo "== 7. lfe-ground invert-attitude: control points of day $held_out's passes -> camera attitude -> series ref -> camera"
mapfile -t day_gcp < <(for f in "$gen"/gcp/*.csv; do
  awk -F, -v lo=$((t0 + (held_out - 1) * 86400)) -v hi=$((t0 + held_out * 86400)) -v f="$f" \
    'NR == 4 { if ($2 >= lo && $2 < hi) print "--gcp\n" f; exit }' "$f"; done)
if [ ${#day_gcp[@]} -gt 0 ]; then
  for src in replay truth; do
    ref=(--replay "$out/replay-with.csv"); [ "$src" = truth ] && ref=(--truth "$day_truth")
    "$bin/lfe-ground" invert-attitude --scenario "$scenario" "${day_gcp[@]}" "${ref[@]}" \
      --out "$out/series-external-$src.csv" >"$out/invert-$src.txt"
  done
  grep -v '^  ' "$out/invert-truth.txt" | sed 's/^/   /'
fi

python3 - "$out" "$gen" "$held_out" "${fit_days[@]}" <<'PY'
import json, sys
out, gen, held = sys.argv[1], sys.argv[2], int(sys.argv[3])
fit_days = [int(x) for x in sys.argv[4:]]
ev = json.load(open(f"{out}/internal-eval.json"))
internal = {
    "fit_days": fit_days,
    "held_out_days": [held],
    "harmonics": ev["harmonics"],
    "pairs": ev["pairs"],
    "mode_switches": ev["mode_switches"],
    "mode_switch_jump_max_arcsec": ev["mode_switch_jump_max_arcsec"],
    "mode_switch_jump_rms_arcsec": ev["mode_switch_jump_rms_arcsec"],
    "board_reference_error": {n: json.load(open(f"{out}/replay-{n}.error.json")) for n in ("without", "with")},
}
try:
    internal["fit"] = json.load(open(f"{out}/fit-report.json"))
except (OSError, ValueError):
    pass
report = {"scenario": json.load(open(f"{gen}/summary.json")), "internal": internal}
import csv, os
if os.path.exists(f"{out}/series-external-truth.csv"):
    rows = {k: list(csv.DictReader(open(f"{out}/series-external-{k}.csv"))) for k in ("replay", "truth")}
    axes = ("yaw", "roll", "pitch")
    by_t = {r["t_gps_s"]: r for r in rows["replay"]}  # the same windows, paired by their time
    pairs = [(by_t[t["t_gps_s"]], t) for t in rows["truth"] if t["t_gps_s"] in by_t]
    diff = {a: max((abs(float(r[a + "_as"]) - float(t[a + "_as"])) for r, t in pairs), default=0.0) for a in axes}
    report["external"] = {"windows": len(rows["truth"]), "series_truth": rows["truth"], "series_replay": rows["replay"],
                          "replay_minus_truth_max_arcsec": diff}
    print(f"   external series: {len(rows['truth'])} windows; board reference vs truth reference, max |diff| "
          + ", ".join(f"{a} {diff[a]:.2f}\"" for a in axes))
json.dump(report, open(f"{out}/report.json", "w"), indent=2)
worst = max(m["after_rms_arcsec"] for m in ev["pairs"].values())
b = internal["board_reference_error"]
print(f"   harmonics M = {ev['harmonics']}; worst mode after RMS {worst:.3f}\"; "
      f"mode-switch jump max {ev['mode_switch_jump_max_arcsec']['before']:.2f}\" -> {ev['mode_switch_jump_max_arcsec']['after']:.2f}\"")
print(f"   board reference-datum attitude RMS (noise included): {b['without']['rms_arcsec']:.2f}\" without, "
      f"{b['with']['rms_arcsec']:.2f}\" with the table")
print(f"   written: {out}/report.json, detect/, fit/ (plots), model-internal.json, table-internal.bin, replay CSVs, series-external-*.csv")
PY

echo "== 8. Table uplink mid-pass: first hour of day $held_out, TCs from +1200 s, ACTIVATE at +1800 s (docs/design/uplink.md)"
python3 - "$day_tel" "$out/uplink-hour.bin" 3600 <<'PY'
import struct, sys
src, dst, span = sys.argv[1], sys.argv[2], float(sys.argv[3])
data = open(src, "rb").read()
at, t0 = 0, None
while at + 13 <= len(data):  # whole packets until the first one an hour after the first
    n = struct.unpack(">H", data[at + 4:at + 6])[0] + 7
    coarse, = struct.unpack(">I", data[at + 6:at + 10])
    t0 = coarse if t0 is None else t0
    if coarse - t0 >= span:
        break
    at += n
open(dst, "wb").write(data[:at])
PY
t_day=$(python3 -c "import struct; d=open('$out/uplink-hour.bin','rb').read(13); print(struct.unpack('>I', d[6:10])[0])")
"$bin/lfe-ground" uplink --table "$out/table-internal.bin" --out "$out/uplink-tc.bin" --max-packet 256 \
  --start $((t_day + 1200)) --spacing 2 --activate-at $((t_day + 1800)) | sed 's/^/   /'
rm -f "$out/uplink-store.bin"
"$bin/lfe-sim" replay --quiet --telemetry "$out/uplink-hour.bin" --mission "$gen/mission.json" \
  --commands "$out/uplink-tc.bin" --store "$out/uplink-store.bin" --tm "$out/uplink-tm.bin" \
  --out "$out/uplink-replay.csv" 2>"$out/uplink-replay.summary.txt"
grep -E '^(uplink|  )' "$out/uplink-replay.summary.txt" | sed 's/^/   /'
python3 - "$out" "$day_truth" "$bin" <<'PY'
import csv, json, subprocess, sys
out, truth, b = sys.argv[1], sys.argv[2], sys.argv[3]
rows = list(csv.reader(open(f"{out}/uplink-replay.csv")))
head, body = rows[0], rows[1:]
tid = head.index("table_id")
switch = next(i for i, r in enumerate(body) if r[tid] != "0")
err = {}
for name, part in (("before", body[:switch]), ("after", body[switch:])):
    with open(f"{out}/uplink-{name}.csv", "w", newline="") as f:
        csv.writer(f).writerows([head] + part)
    err[name] = json.loads(subprocess.run([f"{b}/lfe-sim", "compare", "--reference", "--truth", truth, "--replay",
                                           f"{out}/uplink-{name}.csv", "--json"], check=True,
                                          capture_output=True, text=True).stdout)
summary = open(f"{out}/uplink-replay.summary.txt").read().splitlines()
line = next(l for l in summary if l.startswith("uplink:"))
acks = dict(kv.split("=") for kv in line.split("acks:")[1].split(";")[0].split())
events = dict(kv.split("=") for kv in line.split("events:")[1].split())
report = json.load(open(f"{out}/report.json"))
report["uplink"] = {
    "telecommands": int(line.split("telecommands ")[1].split(";")[0]),
    "acks_by_reason": {k: int(v) for k, v in acks.items()},
    "events": {k: int(v) for k, v in events.items()},
    "switch_cycle": switch, "switch_t_gps_s": float(body[switch][0]),
    "table_id_before": int(body[switch - 1][tid]), "table_id_after": int(body[switch][tid]),
    "board_reference_error_before": err["before"], "board_reference_error_after": err["after"],
}
json.dump(report, open(f"{out}/report.json", "w"), indent=2)
u = report["uplink"]
print(f"   table_id {u['table_id_before']} -> {u['table_id_after']} at cycle {switch} (t = {u['switch_t_gps_s']:.1f} s GPS); "
      f"reference-datum attitude RMS {err['before']['rms_arcsec']:.2f}\" before, {err['after']['rms_arcsec']:.2f}\" after")
print(f"   written: {out}/report.json (uplink), uplink-tc.bin, uplink-tm.bin, uplink-store.bin, uplink-replay.csv")
PY
