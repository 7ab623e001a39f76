#!/usr/bin/env bash
# Regenerates the golden replay output after a reviewed change of numeric behaviour.
# The recording itself (telemetry.bin, table.bin, mission.json) is fixed input: it was made once
# with `lfe-sim simple` (see tests/golden/README.md) and is not regenerated here.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
sim=${1:-$here/../../build/host/bin/lfe-sim}
"$sim" replay --quiet --hex --telemetry "$here/telemetry.bin" --table "$here/table.bin" \
  --mission "$here/mission.json" --out "$here/replay.hex.csv"
echo "updated $here/replay.hex.csv: review the diff (git diff --stat tests/golden) before committing"
