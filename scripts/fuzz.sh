#!/usr/bin/env bash
# Coverage-guided fuzzing of the parsers that read users' files (fuzz/README.md).
#   scripts/fuzz.sh [SECONDS]           build the `fuzz` preset, run every target for SECONDS
#                                       (default 600) one after another, print one table
#   scripts/fuzz.sh --ci [SECONDS]      build, then `ctest --preset fuzz`: each target for
#                                       SECONDS (default 30) as the test fuzz.NAME
#   scripts/fuzz.sh --run NAME SECONDS  run one target (what each ctest test calls) and print its row
# Exit status 1 when any target reports a crash, a leak, a UBSan report, a
# timeout or an out-of-memory; the input is kept in build/fuzz/fuzz/artifacts/NAME/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HERITAGE_FUZZ_BUILD:-$root/build/fuzz}
jobs=${HERITAGE_FUZZ_JOBS:-$(nproc)}

usage() { echo "usage: scripts/fuzz.sh [SECONDS] | --ci [SECONDS] | --run NAME SECONDS" >&2; exit 2; }

build_targets() {  # $1 = value of HERITAGE_FUZZ_SECONDS for the ctest tests
  (cd "$root" && cmake --preset fuzz -DHERITAGE_FUZZ_SECONDS="$1" >/dev/null &&
     cmake --build --preset fuzz -j "$jobs")
}

header() {
  printf '%-10s %5s %11s %8s %6s %6s %7s  %s\n' target sec execs exec/s cov ft corpus result
}

# Runs fuzz_$1 for $2 seconds; prints its table row; returns 1 on a finding.
run_one() {
  local name=$1 seconds=$2
  local bin=$build/fuzz/fuzz_$name seeds=$root/fuzz/corpus/$name
  local work=$build/fuzz/work/$name artifacts=$build/fuzz/artifacts/$name log=$build/fuzz/logs/$name.log
  [[ -x $bin ]] || { echo "fuzz.sh: $bin is not built (scripts/fuzz.sh builds it)" >&2; return 1; }
  [[ -d $seeds ]] || { echo "fuzz.sh: no seed corpus $seeds" >&2; return 1; }
  # A fresh working corpus each run, so that figures compare across runs.
  rm -rf "$work"
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  local extra=()
  case $name in
    csv) extra=(-max_len=16384 -malloc_limit_mb=512) ;;  # an allocation out of proportion to the file is a finding
    study_db) extra=(-max_len=2048) ;;
    *) extra=(-max_len=8192) ;;
  esac
  local rc=0
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/support/lsan.supp:print_suppressions=0} \
    "$bin" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "${extra[@]}" "$work" "$seeds" >"$log" 2>&1 || rc=$?
  local execs rate cov ft corpus result
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corpus=$(grep -o 'corp: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  if grep -q 'ERROR: LeakSanitizer' "$log"; then result=leak
  elif grep -q 'runtime error:' "$log"; then result=ubsan
  elif grep -q 'ERROR: AddressSanitizer' "$log"; then result=crash:asan
  elif grep -q 'libFuzzer: timeout' "$log"; then result=timeout
  elif grep -q 'libFuzzer: out-of-memory\|malloc limit' "$log"; then result=oom
  elif grep -q 'libFuzzer: deadly signal' "$log"; then result=crash:abort
  elif ((rc != 0)); then result="error:rc=$rc"
  else result=ok
  fi
  if [[ $result != ok ]]; then
    local artifact
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    result="$result ${artifact:-(no artifact)} (log: $log)"
  fi
  printf '%-10s %5s %11s %8s %6s %6s %7s  %s\n' "$name" "$seconds" "${execs:-?}" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "${corpus:-?}" "$result"
  [[ $result == ok ]]
}

case ${1:-} in
  --run)
    (($# == 3)) || usage
    header
    run_one "$2" "$3"
    ;;
  --ci)
    seconds=${2:-30}
    build_targets "$seconds"
    cd "$root" && ctest --preset fuzz -j "$jobs"
    ;;
  ''|[0-9]*)
    seconds=${1:-600}
    build_targets 30
    echo "fuzz.sh: each target for $seconds s, one at a time (load: $(cut -d' ' -f1-3 /proc/loadavg))"
    header
    failed=0
    for bin in "$build"/fuzz/fuzz_*; do
      [[ -x $bin && ! -d $bin ]] || continue
      run_one "${bin##*/fuzz_}" "$seconds" || failed=1
    done
    exit $failed
    ;;
  *) usage ;;
esac
