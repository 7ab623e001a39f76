#!/usr/bin/env bash
# run.sh BUILD_DIR SECONDS: runs every libFuzzer target of the fuzz build (BUILD_DIR/fuzz-targets.txt)
# for SECONDS each, from its committed seeds (tests/fuzz/<target>/, read only) plus a working
# corpus under BUILD_DIR/corpus/<target>/ that grows across runs. Fails if any target reports a
# finding: crash or violated property (abort), sanitizer report, leak, timeout (> 10 s for one
# input), out of memory (> 2048 MB). Reproducers land in BUILD_DIR/artifacts/<target>/; replay
# one with BUILD_DIR/bin/fuzz_<target> FILE (or build/host/bin/fuzz_replay_<target> FILE).
# Per target: execs, execs/s, corpus size, coverage (libFuzzer's final stats) in
# BUILD_DIR/summary.txt.
set -uo pipefail
build=$1
seconds=$2
src=$(cd "$(dirname "$0")" && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [ -x /usr/bin/llvm-symbolizer-14 ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/bin/llvm-symbolizer-14
fi
summary="$build/summary.txt"
printf '%-16s %8s %10s %9s %8s %6s %s\n' target seconds execs execs/s corpus cov result >"$summary"
failed=()
while read -r t; do
  [ -n "$t" ] || continue
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t/"
  log="$build/logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  # One job, one worker: the machine's two cores are shared. -max_len covers the largest seed
  # (a table of M = 8 with every set: 1,496 octets; streams of a few packets).
  "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=8192 -print_final_stats=1 -artifact_prefix="$artifacts" \
      "$corpus" "$src/$t" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  files=$(ls "$corpus" | wc -l)
  if [ $rc -eq 0 ]; then result=ok; else result="FINDING (rc $rc, $log)"; failed+=("$t"); fi
  printf '%-16s %8s %10s %9s %8s %6s %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "$files" \
      "${cov:-?}" "$result" >>"$summary"
done <"$build/fuzz-targets.txt"
cat "$summary"
if [ ${#failed[@]} -ne 0 ]; then
  echo "make fuzz: FINDINGS in ${failed[*]}" >&2
  for t in "${failed[@]}"; do
    grep -E 'ERROR|SUMMARY|property violated|runtime error|Test unit written' "$build/logs/$t.log" | head -10 >&2
  done
  exit 1
fi
echo "make fuzz: no findings"
