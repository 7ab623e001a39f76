#!/usr/bin/env bash
# Runs a Cortex-M7 ELF on qemu-system-arm -M mps2-an500 with semihosting (stdio and the command
# line reach the host; files are opened by their host paths). Used as CTest's cross-compiling
# emulator. Semihosting cannot carry the program's exit status, so a CppUTest runner's verdict
# is read from its summary line: "OK (" passes, anything else fails.
set -uo pipefail
elf=$1; shift
semi="enable=on,target=native,arg=$(basename "$elf")"
for a in "$@"; do semi="$semi,arg=$a"; done
log=$(mktemp)
timeout "${LFE_QEMU_TIMEOUT:-900}" qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
  -semihosting-config "$semi" -kernel "$elf" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
if grep -q "^Errors (" "$log"; then rc=1; elif grep -q "^OK (" "$log"; then rc=0; fi
rm -f "$log"
exit "$rc"
