#!/usr/bin/env bash
# Regenerates the golden replay outputs after a reviewed change of numeric behaviour.
# The recording itself (telemetry.bin, table.bin, mission.json) is fixed input: it was made once
# with `lfe-sim simple` (see tests/golden/README.md) and is not regenerated here.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
sim=${1:-$here/../../build/host/bin/lfe-sim}
tmp=$(mktemp -d)
"$sim" replay --quiet --hex --telemetry "$here/telemetry.bin" --table "$here/table.bin" \
  --mission "$here/mission.json" --out "$here/replay.hex.csv" --tm "$tmp/tm.bin" 2>"$here/summary.txt"
sha256sum <"$tmp/tm.bin" | sed 's/-$/tm.bin/' >"$here/tm.sha256"
rm -rf "$tmp"
echo "updated $here/{replay.hex.csv,tm.sha256,summary.txt}: review the diff (git diff tests/golden) before committing"
