#!/usr/bin/env bash
# GLD-001: replay the golden recording and compare the hex CSV byte for byte.
set -euo pipefail
sim=$1; dir=$2; out=$3
mkdir -p "$out"
"$sim" replay --quiet --hex --telemetry "$dir/telemetry.bin" --table "$dir/table.bin" \
  --mission "$dir/mission.json" --out "$out/replay.hex.csv" 2>"$out/summary.txt"
if cmp -s "$out/replay.hex.csv" "$dir/replay.hex.csv"; then
  echo "golden: $(($(wc -l <"$dir/replay.hex.csv") - 1)) cycles bit-identical"
  exit 0
fi
echo "golden: replay output differs from tests/golden/replay.hex.csv:"
diff "$dir/replay.hex.csv" "$out/replay.hex.csv" | head -20
exit 1
