#!/usr/bin/env bash
# Static analysis of fsw/ and hal/ (hal/host/ included): clang-tidy-14 (.clang-tidy) and cppcheck
# 2.10, both over the host preset's compile database; then cppcheck's MISRA addon as information.
#   tests/static_analysis.sh [--no-misra]        (make static-analysis; docs/design/verification.md)
# Environment: BUILD_DIR (compile database, default build/host: configured with `cmake --preset host`
# when missing, nothing is built), JOBS (parallel clang-tidy / cppcheck processes, default 2).
# Prints every finding and a closing line `N passed, M failed` (one check per tool); exits 1 on
# any finding of either tool. The MISRA rule counts never fail the run.
# Outputs in build/static-analysis/: clang-tidy.txt, cppcheck.txt, misra.txt, misra-table.md, logs.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build_dir=${BUILD_DIR:-build/host}
jobs=${JOBS:-2}
out=build/static-analysis
run_misra=1
[ "${1:-}" = "--no-misra" ] && run_misra=0


for tool in clang-tidy-14 cppcheck python3; do
  command -v "$tool" >/dev/null || { echo "static-analysis: $tool missing (toolchain/install-lint-deps.sh)" >&2; exit 2; }
done
if [ ! -f "$build_dir/compile_commands.json" ]; then
  cmake --preset host >/dev/null || { echo "static-analysis: cannot configure $build_dir" >&2; exit 2; }
fi
rm -rf "$out/tidy" "$out/db"
mkdir -p "$out/tidy" "$out/db" "$out/cppcheck-cache" "$out/misra-cache"

# The file list: every .cpp of fsw/ and hal/ (headers are analysed through them). Each must be in
# the compile database; the database given to the tools holds exactly these entries.
mapfile -t files < <(find fsw hal -name '*.cpp' | LC_ALL=C sort)
python3 - "$build_dir/compile_commands.json" "$out/db/compile_commands.json" "$root" "${files[@]}" <<'EOF' || exit 2
import json, os, sys
src, dst, root, files = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
db = {os.path.realpath(e["file"]): e for e in json.load(open(src))}
missing = [f for f in files if os.path.realpath(os.path.join(root, f)) not in db]
if missing:
    sys.exit("static-analysis: not in %s (configure with the host preset): %s" % (src, " ".join(missing)))
json.dump([db[os.path.realpath(os.path.join(root, f))] for f in files], open(dst, "w"), indent=1)
EOF
tidy_files=()
for f in "${files[@]}"; do
  tidy_files+=("$f")
done
echo "static-analysis: ${#files[@]} TUs of fsw/ and hal/ (clang-tidy: ${#tidy_files[@]}, cppcheck: ${#files[@]}), $jobs jobs"

# TEMPORARY: findings in files this branch may not edit, for their owners to fix (one line per
# finding, with the recommended fix). Empty the file once they are fixed: then any finding fails.
KNOWN_FINDINGS=${KNOWN_FINDINGS-tests/static_analysis/known-findings.txt}

passed=0
failed=0
# verdict TOOL FINDINGS_FILE RC: prints each finding (known ones marked); passes when every finding
# is a known one, every known line of TOOL matched, and the tool itself ran cleanly.
verdict() {
  local tool=$1 list=$2 rc=$3 result n_new n_known n_stale
  result=$(python3 tests/static_analysis/classify.py "$tool" "$list" "$root" "$KNOWN_FINDINGS")
  echo "$result" | grep -v '^RESULT '
  read -r _ n_new n_known n_stale < <(echo "$result" | grep '^RESULT ')
  if [ "$n_new" -eq 0 ] && [ "$n_stale" -eq 0 ] && [ "$rc" -eq 0 ]; then
    passed=$((passed + 1))
    echo "$tool: PASSED (0 new findings; $n_known known, in files owned elsewhere: $KNOWN_FINDINGS)"
  else
    failed=$((failed + 1))
    echo "$tool: FAILED ($n_new new findings, $n_stale stale known lines, tool status $rc)"
  fi
}

# ---- clang-tidy: one process per TU, $jobs at a time; a finding in a header is printed once ----
echo "== clang-tidy ($(clang-tidy-14 --version | grep -o 'version [0-9.]*')) =="
t0=$(date +%s)
export root out
printf '%s\n' "${tidy_files[@]}" | xargs -P "$jobs" -I{} sh -c '
  log="$out/tidy/$(echo "$1" | tr / _).log"
  clang-tidy-14 -p "$out/db" --quiet --header-filter="^$root/(fsw|hal)/" "$@" >"$log" 2>&1
  echo "rc=$?" >>"$log"' _ {} --extra-arg=-Wno-unknown-warning-option
grep -hE '^[^ ]+:[0-9]+:[0-9]+: (warning|error): ' "$out"/tidy/*.log | LC_ALL=C sort -u >"$out/clang-tidy.txt"
tidy_n=$(wc -l <"$out/clang-tidy.txt")
tidy_rc=0
if grep -qvx 'rc=0' <(grep -h '^rc=' "$out"/tidy/*.log); then tidy_rc=1; fi
echo "clang-tidy: $(( $(date +%s) - t0 )) s, $tidy_n findings (logs: $out/tidy/)"
verdict clang-tidy "$out/clang-tidy.txt" "$tidy_rc"

# ---- cppcheck: the compile database's defines and include paths. Eigen and the standard library
# are -isystem / system headers: cppcheck 2.10 does not follow -isystem (the headers stay
# unparsed), and anything reported under /usr/include is suppressed all the same. ----
echo "== cppcheck ($(cppcheck --version)) =="
t0=$(date +%s)
cppcheck --project="$out/db/compile_commands.json" \
  --enable=warning,style,performance,portability --inline-suppr --error-exitcode=1 \
  --suppress='*:/usr/include/*' --cppcheck-build-dir="$out/cppcheck-cache" -j "$jobs" --quiet \
  --template='{file}:{line}:{column}: {severity}: {message} [{id}]' 2>"$out/cppcheck.txt"
cpp_rc=$?
grep -E '^[^ ]+:[0-9]+:[0-9]+: ' "$out/cppcheck.txt" >"$out/cppcheck-findings.txt"
[ "$cpp_rc" -eq 1 ] && [ -s "$out/cppcheck-findings.txt" ] && cpp_rc=0  # --error-exitcode: judged below
if grep -qvE '^[^ ]+:[0-9]+:[0-9]+: ' "$out/cppcheck.txt"; then  # a message that is not a finding
  cat "$out/cppcheck.txt"; cpp_rc=2
fi
echo "cppcheck: $(( $(date +%s) - t0 )) s, $(wc -l <"$out/cppcheck-findings.txt") findings"
verdict cppcheck "$out/cppcheck-findings.txt" "$cpp_rc"

# ---- MISRA addon: information only, never fails. cppcheck 2.10's misra.py is a MISRA C:2012
# checker; on C++ sources it runs only the rules it maps to MISRA C++:2008 (2.2, 2.3, 4.2, 7.1,
# 7.2, 12.3, 12.4, 13.5, 17.2, 19.1). No rule texts are shipped: counts by rule number. ----
if [ $run_misra -eq 1 ]; then
  echo "== MISRA addon (information, not a pass/fail check) =="
  t0=$(date +%s)
  py=$(command -v /usr/bin/python3 || command -v python3)
  cppcheck --project="$out/db/compile_commands.json" --addon=misra --addon-python="$py" \
    --suppress='*:/usr/include/*' --cppcheck-build-dir="$out/misra-cache" -j "$jobs" --quiet \
    --template='{file}:{line}:{column}: {id}' 2>"$out/misra.raw"
  grep -E ': misra-' "$out/misra.raw" | LC_ALL=C sort -u >"$out/misra.txt"
  python3 - "$out/misra.txt" >"$out/misra-table.md" <<'EOF'
import collections, sys
areas = ("fsw", "hal", "hal/host")
count = collections.defaultdict(collections.Counter)
for line in open(sys.argv[1]):
    path, rule = line.split(":")[0], line.rsplit(": ", 1)[1].strip()
    area = "hal/host" if path.startswith("hal/host/") else path.split("/")[0]
    count[rule][area] += 1
def key(rule):
    return tuple(int(x) for x in rule.rsplit("-", 1)[1].split("."))
print("| rule (cppcheck id) | fsw/ | hal/ (on-board) | hal/host/ | total |")
print("|---|---|---|---|---|")
for rule in sorted(count, key=key):
    c = count[rule]
    print("| %s | %s |" % (rule, " | ".join(str(c[a]) for a in areas) + " | %d" % sum(c.values())))
tot = collections.Counter()
for c in count.values():
    tot.update(c)
print("| all | %s |" % (" | ".join(str(tot[a]) for a in areas) + " | %d" % sum(tot.values())))
EOF
  cat "$out/misra-table.md"
  echo "misra: $(wc -l <"$out/misra.txt") reports (information; list: $out/misra.txt), $(( $(date +%s) - t0 )) s"
fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
