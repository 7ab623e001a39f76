#!/usr/bin/env bash
# seeds_check.sh GENERATOR SOURCE_DIR OUT_DIR TARGET...: the committed seed corpora
# (SOURCE_DIR/<target>/) are exactly what the generator writes (tests/fuzz/make_seeds.cpp).
# A difference means the generator or an encoder changed: `make fuzz-seeds` rewrites them, and
# the diff is reviewed like any source change.
set -euo pipefail
gen=$1 src=$2 out=$3
shift 3
rm -rf "$out"
"$gen" "$out"
rc=0
for t in "$@"; do
  if ! diff -r "$src/$t" "$out/$t"; then
    echo "seeds of $t differ from the generator's (make fuzz-seeds rewrites them)" >&2
    rc=1
  fi
  echo "$t: $(ls "$out/$t" | wc -l) seeds, as committed"
done
exit $rc
