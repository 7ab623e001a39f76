#!/usr/bin/env bash
# CFG-001: the mission configuration (fsw/common/config.hpp). Compiles tests/config/config_probe.cpp
# (syntax only) with the compiler and flags of the flight code:
#   1. without a mission header: the defaults of the ICDs reach the units;
#   2. with tests/config/mission_cfg_example.hpp: its values reach the units;
#   3. with each out-of-bound or conflicting value: the compilation fails, naming the macro.
# usage: tests/config_check.sh CXX   (from CTest: config.mission_header)
set -euo pipefail
cxx=${1:-c++}
root=$(cd "$(dirname "$0")/.." && pwd)
flags=(-std=c++17 -fsyntax-only -Wall -Wextra -Werror -DEIGEN_DONT_VECTORIZE -DEIGEN_NO_MALLOC
       -I"$root/fsw" -I"$root/hal" -I"$root/tests/config" -isystem /usr/include/eigen3)
probe=$root/tests/config/config_probe.cpp
fail=0
ok() { echo "config_check: ok: $*"; }
bad() { echo "config_check: FAILED: $*" >&2; fail=1; }

if "$cxx" "${flags[@]}" -DEXPECT_APID_A=0x101 -DEXPECT_APID_C=0x103 -DEXPECT_MAX_TC=1024 -DEXPECT_HISTORY=8 "$probe"; then
  ok "defaults (APIDs 0x101/0x103, TC 1024 octets, history 8)"
else bad "defaults"; fi
if "$cxx" "${flags[@]}" '-DLFE_MISSION_CONFIG="mission_cfg_example.hpp"' \
     -DEXPECT_APID_A=0x201 -DEXPECT_APID_C=0x203 -DEXPECT_MAX_TC=512 -DEXPECT_HISTORY=16 "$probe"; then
  ok "mission header (APIDs 0x201/0x203, TC 512 octets, history 16)"
else bad "mission header"; fi

# Each case: a -D setting and the macro the compiler's message must name.
cases=(
  "-DLFE_CFG_HEAD_HISTORY=1|LFE_CFG_HEAD_HISTORY"
  "-DLFE_CFG_MAX_TC_BYTES=8192|LFE_CFG_MAX_TC_BYTES"
  "-DLFE_CFG_APID_GPS=0x101|LFE_CFG_APID_"
  "-DLFE_CFG_APID_ATTITUDE_TM=0x7FF|LFE_CFG_APID_"
  "-DLFE_CFG_APID_STAR_C=0x105|LFE_CFG_APID_STAR_A/B/C"
  "-DLFE_CFG_MIN_DUMP_SEGMENT_BYTES=256|LFE_CFG_MIN_DUMP_SEGMENT_BYTES"
  "-DLFE_CFG_GPS_RADIUS_MIN_M=9e6|LFE_CFG_GPS_RADIUS_MIN_M"
  "-DLFE_CFG_GPS_FRESH_S=0.0|LFE_CFG_ default limits"
)
for c in "${cases[@]}"; do
  def=${c%%|*}; want=${c#*|}
  if out=$("$cxx" "${flags[@]}" "$def" "$root/fsw/common/config.hpp" 2>&1); then
    bad "$def compiled"
  elif grep -E "static.?assert" <<<"$out" | grep -q "$want"; then
    ok "$def refused ($want)"
  else
    bad "$def failed without naming $want: $(grep -m1 error <<<"$out")"
  fi
done
[ "$fail" -eq 0 ] && echo "config_check: passed" || { echo "config_check: FAILED" >&2; exit 1; }
