#!/usr/bin/env bash
# AUD-002: the symbol audit is able to fail: an archive that calls malloc, sin and throws must be
# refused, one that calls only memcpy must pass.
set -uo pipefail
cxx=$1; out=$2; here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/bad" "$out/good"
cat >"$out/bad.cpp" <<'SRC'
#include <cmath>
#include <cstdlib>
#include <stdexcept>
void* keep(unsigned long n) { return std::malloc(n); }
double f(double x) { if (x < 0) throw std::runtime_error("x"); return std::sin(x); }
SRC
cat >"$out/good.cpp" <<'SRC'
#include <cstring>
void g(char* d, const char* s, unsigned long n) { std::memcpy(d, s, n); }
SRC
"$cxx" -O2 -c "$out/bad.cpp" -o "$out/bad.o" && "$cxx" -O2 -c "$out/good.cpp" -o "$out/good.o" || exit 1
for d in bad good; do
  rm -f "$out/$d/liblfe_fsw.a" "$out/$d/liblfe_hal.a"
  ar rcs "$out/$d/liblfe_fsw.a" "$out/$d.o"; ar rcs "$out/$d/liblfe_hal.a" "$out/good.o"
done
fail=0
if "$here/audit_symbols.sh" "$out/bad" >"$out/bad.log" 2>&1; then echo "FAIL: audit passed an archive with malloc/sin/throw"; fail=1; fi
for s in malloc sin __cxa_throw; do grep -qE "FORBIDDEN in [^:]*: $s\$" "$out/bad.log" || { echo "FAIL: audit did not name $s"; fail=1; }; done
"$here/audit_symbols.sh" "$out/good" >"$out/good.log" 2>&1 || { echo "FAIL: audit refused memcpy only"; cat "$out/good.log"; fail=1; }
[ $fail -eq 0 ] && echo "1 passed, 0 failed" || echo "0 passed, 1 failed"
exit $fail
