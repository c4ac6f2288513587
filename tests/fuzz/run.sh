#!/usr/bin/env bash
# Runs each reader's libFuzzer target for a bounded time on a corpus seeded with the bundled
# scenes and models. Usage: tests/fuzz/run.sh [BUILD_DIR] [SECONDS_PER_TARGET]
# (defaults: build-fuzz, 60), the targets OLP_FUZZ_JOBS at a time (default: the cores). A crash,
# a sanitizer report, a leak or an input that takes more than 10 s stops that target and makes
# the run exit non-zero; the input is kept in BUILD_DIR/fuzz-artifacts.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build-fuzz}" && pwd)
seconds=${2:-60}
artifacts=$build/fuzz-artifacts
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

seed() {  # seed KIND FILES...: a folder of seeds for KIND
  local kind=$1
  shift
  mkdir -p "$work/seeds-$kind"
  for f in "$@"; do cp "$f" "$work/seeds-$kind/$(echo "$f" | tr / _)"; done
}
cd "$root"
seed olp scenes/*/*.olp scenes/*/*/*.olp tests/fuzz/seeds/olp/*.olp
seed pts scenes/*/*.pts scenes/*/*/*.pts
seed robot robots/*/*.robot
seed byu tests/fuzz/seeds/byu/*.byu
seed movemaster scenes/movemaster/*/*.mvm
seed twin scenes/movemaster/*/*.mvm

# The targets run side by side, as many at a time as there are cores (OLP_FUZZ_JOBS), each for
# the whole time given; their results are printed in a fixed order once all have finished.
jobs=${OLP_FUZZ_JOBS:-$(nproc)}
run_one() {  # run_one KIND: writes $work/KIND.log and $work/KIND.rc
  local kind=$1 dict=tests/fuzz/readers.dict rc=0
  [ "$kind" = byu ] && dict=tests/fuzz/byu.dict
  [ "$kind" = movemaster ] && dict=tests/fuzz/movemaster.dict
  [ "$kind" = twin ] && dict=tests/fuzz/movemaster.dict
  mkdir -p "$work/corpus-$kind"
  "$build/tests/fuzz/olp_fuzz_$kind" "$work/corpus-$kind" "$work/seeds-$kind" \
      -dict="$dict" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$artifacts/$kind-" -print_final_stats=1 >"$work/$kind.log" 2>&1 || rc=$?
  echo "$rc" >"$work/$kind.rc"
}
kinds=(olp pts robot byu movemaster twin)
running=0
for kind in "${kinds[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$kind" &
  running=$((running + 1))
done
wait

status=0
for kind in "${kinds[@]}"; do
  log=$work/$kind.log
  if [ "$(cat "$work/$kind.rc")" = 0 ]; then
    result=ok
  else
    result=FAILED
    status=1
    tail -n 60 "$log"
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  secs=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  echo "fuzz $kind: $result, ${runs:-?} inputs in ${seconds} s (${secs:-?}/s), $cov," \
       "corpus $(ls "$work/corpus-$kind" | wc -l) inputs"
done
exit $status
