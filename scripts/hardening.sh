#!/usr/bin/env bash
# hardening.sh: the hardening passes CI runs after test.sh (docs/safety.md): the suite under
# AddressSanitizer + UndefinedBehaviorSanitizer, the threaded tests under ThreadSanitizer,
# then the fuzz targets. Each pass builds only what it runs, in its own folder
# (build-asan/, build-tsan/, build-fuzz/). HAPTO_JOBS sets the job count (default nproc),
# HAPTO_FUZZ_SECONDS the time of each fuzz target (default 45).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
passes=("sanitize.sh asan" "sanitize.sh tsan" "fuzz.sh ${HAPTO_FUZZ_SECONDS:-45}")
summary=()
for pass in "${passes[@]}"; do
  echo "hardening.sh: $pass" >&2
  start=$SECONDS
  # shellcheck disable=SC2086  # the pass and its argument
  ./scripts/$pass
  summary+=("$pass: $((SECONDS - start)) s")
  echo "hardening.sh: $pass passed in $((SECONDS - start)) s" >&2
done
printf 'hardening.sh: %s\n' "${summary[@]}"
