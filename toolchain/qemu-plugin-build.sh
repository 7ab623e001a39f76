#!/usr/bin/env bash
# Builds the instruction-counting TCG plugin (toolchain/qemu-plugin/lfe_count.c) for Debian's qemu.
#   toolchain/qemu-plugin-build.sh OUTDIR      -> OUTDIR/lfe_count.so (prints its path)
# Debian's qemu-system-arm / qemu-user 7.2 accept -plugin but ship neither plugins nor the plugin
# header, so the header comes from Debian's own qemu source package: its orig tarball is
# downloaded (apt-get source --download-only, the version of the installed qemu-system-arm when
# the archive still has it) and only include/qemu/qemu-plugin.h is extracted from it. As for
# CppUTest (toolchain/cpputest-for-target.sh), the deb-src list is derived at run time from this
# machine's apt sources in a private directory: the repository names no package host and the
# system's sources stay untouched. Cached: the header in OUTDIR/include, the .so rebuilt only when
# the plugin source is newer.
set -euo pipefail
out=$1
root=$(cd "$(dirname "$0")/.." && pwd)
src=$root/toolchain/qemu-plugin/lfe_count.c
so=$out/lfe_count.so
hdr=$out/include/qemu-plugin.h
mkdir -p "$out/include"

if [ ! -f "$hdr" ]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  mkdir -p "$work/src"
  # shellcheck source=toolchain/deb-src.sh
  . "$root/toolchain/deb-src.sh"
  deb_src_setup "$work" || { echo "qemu-plugin-build: no apt sources found" >&2; exit 1; }
  ver=$(dpkg-query -W -f='${source:Version}' qemu-system-arm 2>/dev/null || true)
  # The installed version's source if the archive has it, else the archive's current one (the
  # plugin API of a Debian stable release does not change within it; the version is printed).
  if ! (cd "$work/src" && apt-get "${apt_opts[@]}" source --download-only -qq "qemu${ver:+=$ver}" >/dev/null 2>&1); then
    echo "qemu-plugin-build: qemu source $ver not in the archive, taking its current one" >&2
    (cd "$work/src" && apt-get "${apt_opts[@]}" source --download-only -qq qemu >/dev/null)
  fi
  orig=$(find "$work/src" -maxdepth 1 -name 'qemu_*.orig.tar.*' | head -1)
  [ -n "$orig" ] || { echo "qemu-plugin-build: no orig tarball downloaded" >&2; exit 1; }
  # Only the header, by its member path (the tarball's top directory named by wildcard).
  tar -xf "$orig" -C "$work" --no-same-owner --wildcards --no-anchored --strip-components=3 \
    '*/include/qemu/qemu-plugin.h'
  [ -f "$work/qemu-plugin.h" ] || { echo "qemu-plugin-build: qemu-plugin.h not in $orig" >&2; exit 1; }
  mv "$work/qemu-plugin.h" "$hdr"
  echo "qemu-plugin-build: qemu-plugin.h from $(basename "$orig")" >&2
fi

if [ ! -f "$so" ] || [ "$src" -nt "$so" ] || [ "$0" -nt "$so" ]; then
  # shellcheck disable=SC2046
  gcc -std=gnu11 -O2 -Wall -Wextra -Werror -shared -fPIC -I"$out/include" \
    $(pkg-config --cflags glib-2.0) -o "$so.tmp" "$src" $(pkg-config --libs glib-2.0)
  mv "$so.tmp" "$so"
  echo "qemu-plugin-build: built $so" >&2
fi
echo "$so"
