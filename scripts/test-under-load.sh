#!/usr/bin/env bash
# test-under-load.sh [RUNS]: the whole suite RUNS times (default 3) while two busy loops
# load both cores, as a shared CI machine does; every run must be green. Run after
# ./scripts/test.sh (it uses build/). No test may depend on a wall-clock margin: each waits
# for the readiness it needs (docs/safety.md, "A suite that holds on a loaded machine").
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
busy=()
for _ in 1 2; do
  (while :; do :; done) &
  busy+=($!)
done
trap 'kill "${busy[@]}" 2>/dev/null || true' EXIT
for ((k = 1; k <= runs; ++k)); do
  start=$SECONDS
  if ! (cd build && ctest -j2 --timeout 1800 --output-on-failure >"../build/under-load-$k.log" 2>&1); then
    echo "test-under-load: run $k of $runs failed (build/under-load-$k.log)" >&2
    grep -E "Failed|Timeout" "build/under-load-$k.log" >&2 || true
    exit 1
  fi
  echo "test-under-load: run $k of $runs green in $((SECONDS - start)) s ($(grep -oE '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "build/under-load-$k.log" | head -1))" >&2
done
