#!/usr/bin/env bash
# Runs each reader's libFuzzer target for a bounded time on a corpus seeded with the bundled
# scenes and models. Usage: tests/fuzz/run.sh [BUILD_DIR] [SECONDS_PER_TARGET]
# (defaults: build-fuzz, 60). A crash, a sanitizer report, a leak or an input that takes more
# than 10 s stops the run with a non-zero exit; the input is kept in BUILD_DIR/fuzz-artifacts.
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
seed olp scenes/*/*.olp scenes/*/*/*.olp
seed pts scenes/*/*.pts scenes/*/*/*.pts
seed robot robots/*/*.robot
seed byu tests/fuzz/seeds/byu/*.byu

status=0
for kind in olp pts robot byu; do
  dict=tests/fuzz/readers.dict
  [ "$kind" = byu ] && dict=tests/fuzz/byu.dict
  mkdir -p "$work/corpus-$kind"
  log=$work/$kind.log
  if "$build/tests/fuzz/olp_fuzz_$kind" "$work/corpus-$kind" "$work/seeds-$kind" \
      -dict="$dict" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$artifacts/$kind-" -print_final_stats=1 >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
    tail -n 60 "$log"
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  secs=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1)
  echo "fuzz $kind: $result, ${runs:-?} inputs in ${seconds} s (${secs:-?}/s), $cov," \
       "corpus $(ls "$work/corpus-$kind" | wc -l) inputs"
done
exit $status
