#!/usr/bin/env bash
# AUD-001: the on-board libraries reference no heap, exception, unwinding, assert or libm
# transcendental symbol (Release build). Lists every undefined symbol of liblfe_fsw.a and
# liblfe_hal.a and fails on any forbidden one.
set -euo pipefail
lib_dir=$1
forbidden='^(malloc|free|calloc|realloc|aligned_alloc|posix_memalign|_Znw.*|_Zna.*|_Zdl.*|_Zda.*|__cxa_.*|_Unwind_.*|__gxx_personality.*|__assert_fail|__assert_func|abort|(a?(sin|cos|tan)h?|atan2|exp|exp2|expm1|log|log2|log10|log1p|pow|cbrt|hypot|sincos)[fl]?)$'
status=0
for lib in "$lib_dir/liblfe_fsw.a" "$lib_dir/liblfe_hal.a"; do
  [ -f "$lib" ] || { echo "audit: missing $lib"; exit 1; }
  # Undefined in some member and not defined by any member: what the library needs from outside.
  undefined=$(nm -u --format=just-symbols "$lib" | sort -u)
  defined=$(nm --defined-only --format=just-symbols "$lib" | sort -u)
  syms=$(comm -23 <(echo "$undefined") <(echo "$defined"))
  bad=$(echo "$syms" | grep -E "$forbidden" || true)
  echo "audit: $(basename "$lib") needs from outside: $(echo $syms | tr '\n' ' ')"
  if [ -n "$bad" ]; then
    for b in $bad; do echo "audit: FORBIDDEN in $(basename "$lib"): $b"; done
    status=1
  fi
done
[ $status -eq 0 ] && echo "audit: clean (no heap, exceptions, unwinding, assert or libm transcendentals)"
exit $status
