#!/usr/bin/env bash
# LAY-001 (docs/architecture.md, "Folders"): the include arrows run one way.
#   fsw/    includes only fsw/
#   hal/    includes only hal/, fsw/
#   ground/ includes only ground/, hal/, fsw/   (never sim/)
#   sim/    includes only sim/, ground/, hal/, fsw/
#   examples/  includes only hal/, fsw/ (what the installed package holds) and its own files
# Every #include "X" (and <X> when X is a project header) of a C/C++ file in a folder must resolve
# next to the including file or under one of the folder's allowed roots (each root is an include
# directory: fsw/, hal/, ground/, sim/); a header found only under another root, a path that climbs
# out with "..", or one that resolves under two roots (ambiguous) is a violation. The folders'
# CMakeLists.txt must not link a library of a folder they may not include (lfe_sim_* from ground/
# or below, lfe_ground_* from hal/ or fsw/); examples/ links only the exported lfe:: targets.
#   layout_check.sh SOURCE_DIR    check the tree; prints each violation, "N files checked" or fails
#   layout_check.sh --self-test   plants each kind of violation in a copy of a small tree and of the
#                                 real ground/ and checks that each one is found
set -uo pipefail

roots_all=(fsw hal ground sim)
allowed() {  # folder -> the roots it may include
  case $1 in
    fsw) echo "fsw" ;;
    hal) echo "hal fsw" ;;
    ground) echo "ground hal fsw" ;;
    sim) echo "sim ground hal fsw" ;;
    examples) echo "hal fsw" ;;
  esac
}
forbidden_libs() {  # folder -> a regex of the CMake targets it may not link
  case $1 in
    fsw) echo 'lfe_(hal|ground|sim)' ;;
    hal) echo 'lfe_(ground|sim)' ;;
    ground) echo 'lfe_sim' ;;
    sim) echo '' ;;
    examples) echo 'lfe_(fsw|hal|eigen|flight|ground|sim)' ;;
  esac
}

check_tree() {  # root -> 0 if clean; prints violations
  local root=$1 violations=0 files=0 folder f line n inc dir r where angle ok_roots
  local re='^([^:]+):([0-9]+):[[:space:]]*#[[:space:]]*include[[:space:]]*([<"])([^">]+)[">]'
  for folder in "${roots_all[@]}" examples; do
    [ -d "$root/$folder" ] || continue
    ok_roots=$(allowed "$folder")
    files=$((files + $(find "$root/$folder" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \
                                                    -o -name '*.inc' \) | wc -l)))
    while IFS= read -r line; do
      [[ $line =~ $re ]] || continue
      f=${BASH_REMATCH[1]} n=${BASH_REMATCH[2]} angle=${BASH_REMATCH[3]} inc=${BASH_REMATCH[4]}
      dir=${f%/*}
      where=()
      for r in "${roots_all[@]}"; do [ -f "$root/$r/$inc" ] && where+=("$r"); done
      if [ "$angle" = "<" ] && [ ${#where[@]} -eq 0 ]; then continue; fi  # <X>: only project headers count
      if [[ $inc == ../* || $inc == */../* ]]; then
        echo "${f#"$root"/}:$n: includes \"$inc\": no climbing out of the folder (${folder}/ may include only: $ok_roots)"
        violations=$((violations + 1)); continue
      fi
      [ "$angle" = '"' ] && [ -f "$dir/$inc" ] && continue  # next to the including file
      if [ ${#where[@]} -eq 0 ]; then
        echo "${f#"$root"/}:$n: includes \"$inc\", found under none of: $ok_roots"
        violations=$((violations + 1))
      elif [ ${#where[@]} -gt 1 ]; then
        echo "${f#"$root"/}:$n: includes \"$inc\", ambiguous: found under ${where[*]}"
        violations=$((violations + 1))
      elif [[ " $ok_roots " != *" ${where[0]} "* ]]; then
        echo "${f#"$root"/}:$n: includes \"$inc\" = ${where[0]}/$inc: ${folder}/ may include only: $ok_roots"
        violations=$((violations + 1))
      fi
    done < <(grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.cc' --include='*.inc' \
               '^[[:space:]]*#[[:space:]]*include[[:space:]]*["<]' "$root/$folder" | LC_ALL=C sort -t: -k1,1 -k2,2n)
    local libs
    libs=$(forbidden_libs "$folder")
    if [ -n "$libs" ]; then
      while IFS= read -r line; do
        f=${line%%:*} line=${line#*:} n=${line%%:*}
        echo "${folder}/${f#./}:$n: links or names \"$(grep -oE "$libs[A-Za-z0-9_]*" <<<"$line" | head -1)\": ${folder}/ may use only: $ok_roots"
        violations=$((violations + 1))
      done < <(cd "$root/$folder" && find . \( -name CMakeLists.txt -o -name '*.cmake' \) -exec grep -HnE "$libs" {} +)
    fi
  done
  if [ $violations -ne 0 ]; then
    echo "layout: $violations violation(s) in $files files"
    return 1
  fi
  echo "layout: $files files checked, the include arrows run one way"
}

self_test() {
  local tmp fail=0 src
  src=$(cd "$(dirname "$0")/.." && pwd)
  tmp=$(mktemp -d /tmp/lfe-layout-XXXXXX)
  trap 'rm -rf "$tmp"' RETURN
  make_tree() {  # dir: a clean four-folder tree
    rm -rf "$1"; mkdir -p "$1"/fsw/a "$1"/hal/b "$1"/ground/c "$1"/sim/d
    printf '#pragma once\n' >"$1/fsw/a/a.hpp"
    printf '#include "a/a.hpp"\n' >"$1/hal/b/b.hpp"
    printf '#include "b/b.hpp"\n#include "a/a.hpp"\n#include "c.hpp"\n#include <vector>\n' >"$1/ground/c/c.cpp"
    printf '#pragma once\n' >"$1/ground/c/c.hpp"
    printf '#include "c/c.hpp"\n#include "b/b.hpp"\n' >"$1/sim/d/d.hpp"
    printf 'target_link_libraries(x PRIVATE lfe_hal lfe_fsw)\n' >"$1/ground/CMakeLists.txt"
  }
  expect() {  # want(0 clean, 1 violation) pattern what
    local out rc
    out=$(check_tree "$tmp/t" 2>&1); rc=$?
    if { [ "$1" = 0 ] && [ $rc -ne 0 ]; } || { [ "$1" = 1 ] && [ $rc -eq 0 ]; } ||
       { [ -n "$2" ] && ! grep -q -- "$2" <<<"$out"; }; then
      echo "FAIL (self-test): $3"; echo "$out" | sed 's/^/  | /'; fail=$((fail + 1))
    fi
  }
  make_tree "$tmp/t"; expect 0 "" "a clean tree is refused"
  # Each case: the file a line is appended to (created if new) | the line | the report expected |
  # what it checks.
  local cases=(
    'ground/c/c.cpp|#include "d/d.hpp"|ground/c/c.cpp:5: includes "d/d.hpp" = sim/d/d.hpp|ground/ including a sim/ header'
    'ground/c/c.hpp|#include <d/d.hpp>|ground/c/c.hpp:2: includes "d/d.hpp" = sim/d/d.hpp|an angle-bracket sim/ include'
    'ground/c/c.cpp|#include "../../sim/d/d.hpp"|no climbing out|a relative path into sim/'
    'hal/b/b.hpp|#include "c/c.hpp"|hal/b/b.hpp:2: includes "c/c.hpp" = ground/c/c.hpp|hal/ including ground/'
    'fsw/a/a.hpp|#include "b/b.hpp"|fsw/a/a.hpp:2: includes "b/b.hpp" = hal/b/b.hpp|fsw/ including hal/'
    'ground/c/c.cpp|#include "x/missing.hpp"|found under none of|an include found nowhere'
    'sim/c/c.hpp|#pragma once|ambiguous: found under ground sim|a path under two roots'
    'ground/CMakeLists.txt|target_link_libraries(y PRIVATE lfe_sim_core)|ground/CMakeLists.txt:2: links or names "lfe_sim_core"|ground/ linking a sim/ library'
    'examples/e/e.cpp|#include "c/c.hpp"|examples/e/e.cpp:1: includes "c/c.hpp" = ground/c/c.hpp|an example including ground/'
    'examples/e/CMakeLists.txt|target_link_libraries(e PRIVATE lfe_hal)|examples/e/CMakeLists.txt:1: links or names "lfe_hal"|an example linking an in-tree target, not lfe::'
  )
  local c file text pattern what
  for c in "${cases[@]}"; do
    IFS='|' read -r file text pattern what <<<"$c"
    make_tree "$tmp/t"; mkdir -p "$(dirname "$tmp/t/$file")"; printf '%s\n' "$text" >>"$tmp/t/$file"
    expect 1 "$pattern" "$what is not found"
  done
  # A copy of the real fsw/, hal/, ground/, sim/ and examples/: clean, then with one sim/ include planted in a
  # real ground source.
  rm -rf "$tmp/t"; mkdir -p "$tmp/t"
  cp -r "$src/fsw" "$src/hal" "$src/ground" "$src/sim" "$src/examples" "$tmp/t/"
  expect 0 "" "the real tree (copied) is refused"
  printf '#include "world/scenario.hpp"\n' >>"$tmp/t/ground/replay/replay.cpp"
  expect 1 'ground/replay/replay.cpp:[0-9]*: includes "world/scenario.hpp" = sim/world/scenario.hpp' \
    "a sim/ header planted in the real ground/replay/replay.cpp is not found"
  if [ $fail -ne 0 ]; then echo "layout self-test: $fail failed"; return 1; fi
  echo "layout self-test: every planted violation found (12 cases)"
}

if [ "${1:-}" = "--self-test" ]; then
  self_test
else
  check_tree "$(cd "${1:?usage: layout_check.sh SOURCE_DIR | --self-test}" && pwd)"
fi
