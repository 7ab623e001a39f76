#!/usr/bin/env bash
# GLD-001: replay the golden recording; compare the hex CSV, the TM packet stream and the summary
# byte for byte with the reviewed copies in tests/golden/.
set -euo pipefail
sim=$1; dir=$2; out=$3
mkdir -p "$out"
"$sim" replay --quiet --hex --telemetry "$dir/telemetry.bin" --table "$dir/table.bin" \
  --mission "$dir/mission.json" --out "$out/replay.hex.csv" --tm "$out/tm.bin" 2>"$out/summary.txt"
status=0
if cmp -s "$out/replay.hex.csv" "$dir/replay.hex.csv"; then
  echo "golden: $(($(wc -l <"$dir/replay.hex.csv") - 1)) cycles bit-identical"
else
  echo "golden: replay output differs from tests/golden/replay.hex.csv:"
  diff "$dir/replay.hex.csv" "$out/replay.hex.csv" | head -20 || true
  status=1
fi
if [ "$(sha256sum <"$out/tm.bin" | cut -d' ' -f1)" = "$(cut -d' ' -f1 "$dir/tm.sha256")" ]; then
  echo "golden: TM stream ($(stat -c %s "$out/tm.bin") bytes) identical"
else
  echo "golden: TM stream differs from tests/golden/tm.sha256"
  status=1
fi
if cmp -s "$out/summary.txt" "$dir/summary.txt"; then
  echo "golden: summary identical"
else
  echo "golden: summary differs:"; diff "$dir/summary.txt" "$out/summary.txt" || true
  status=1
fi
exit $status
