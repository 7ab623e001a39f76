#!/usr/bin/env bash
# Builds CppUTest for a flight target from Debian's own source package, into PREFIX.
#   toolchain/cpputest-for-target.sh TARGET PREFIX      (TARGET: cortex-m7 | ppc750)
# The deb-src list is derived at run time from this machine's apt sources (a copy with
# "Types: deb-src" in a private directory), so the repository names no package host and the
# system's sources stay untouched. Cached: does nothing when PREFIX/lib/libCppUTest.a exists.
set -euo pipefail
target=$1; prefix=$2
root=$(cd "$(dirname "$0")/.." && pwd)
[ -f "$prefix/lib/libCppUTest.a" ] && exit 0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/src"
# shellcheck source=toolchain/deb-src.sh
. "$root/toolchain/deb-src.sh"
deb_src_setup "$work" || { echo "cpputest-for-target: no apt sources found" >&2; exit 1; }
(cd "$work/src" && apt-get "${apt_opts[@]}" source -qq cpputest >/dev/null)
src=$(find "$work/src" -maxdepth 1 -type d -name 'cpputest-*' | head -1)
[ -n "$src" ] || { echo "cpputest-for-target: source package not unpacked" >&2; exit 1; }
case "$target" in
  cortex-m7)
    tc=$root/toolchain/cortex-m7.cmake
    flags="-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb"
    # newlib has no fork, pthreads or FE_* constants: no fork/mutex support, no extensions
    # library (its IEEE754 exceptions plugin needs FE_*; the project uses none of CppUTestExt).
    extra=(-DEXTENSIONS=OFF -DHAVE_FORK=OFF -DHAVE_PTHREAD_MUTEX_LOCK=OFF) ;;
  ppc750)
    tc=$root/toolchain/ppc750-linux.cmake
    flags="-mcpu=750"
    extra=() ;;
  *) echo "cpputest-for-target: unknown target '$target'" >&2; exit 1 ;;
esac
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$tc" -DCMAKE_BUILD_TYPE=Release \
  -DTESTS=OFF -DLONGLONG=ON "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" \
  -DCMAKE_INSTALL_PREFIX="$prefix" "${extra[@]}" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; exit 1; }
cmake --build "$work/build" -j2 >"$work/build.log" 2>&1 || { tail -30 "$work/build.log" >&2; exit 1; }
cmake --install "$work/build" >/dev/null
echo "cpputest-for-target: CppUTest for $target in $prefix" >&2
