#!/usr/bin/env bash
# fuzz.sh [seconds]: build the libFuzzer targets of fuzz/ with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in build-fuzz/, then run each from its seed corpus
# (fuzz/corpus/TARGET/) for a bounded time (default 45 s each). Fails on any crash, leak,
# timeout (5 s per input) or memory blow-up (2 GB); the input that did it is written to
# build-fuzz/artifacts/TARGET/. HAPTO_JOBS sets the build's job count (default nproc);
# HAPTO_FUZZ_SEED libFuzzer's seed (default 1, so a CI run is repeatable: the same corpus
# and code take the same mutations; set another to explore further by hand).
# Reproduce a finding: build-fuzz/bin/TARGET build-fuzz/artifacts/TARGET/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-45}
seed=${HAPTO_FUZZ_SEED:-1}
jobs=${HAPTO_JOBS:-$(nproc 2>/dev/null || echo 2)}
targets=(fuzz_scene fuzz_mesh_import fuzz_serial fuzz_texture fuzz_volume_mesh)
dir=build-fuzz
if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ is missing (scripts/install-deps.sh installs it)" >&2
  exit 2
fi
# the code under test gets coverage instrumentation (fuzzer-no-link); the targets link libFuzzer
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DHAPTO_WERROR=OFF -DHAPTO_BUILD_TESTS=OFF -DHAPTO_BUILD_BENCH=OFF -DHAPTO_BUILD_FUZZ=ON \
      -DHAPTO_WITH_PYTHON=OFF \
      -DCMAKE_CXX_FLAGS="$flags" >/dev/null
cmake --build "$dir" -j"$jobs" --target "${targets[@]}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# leaks inside assimp itself are known (scripts/lsan.supp); ours are findings
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
failed=()
for t in "${targets[@]}"; do
  # new inputs go to build-fuzz/corpus/TARGET; the seeds in the repo are only read
  mkdir -p "$dir/corpus/$t" "$dir/artifacts/$t"
  echo "fuzz.sh: $t for ${seconds} s, seed $seed" >&2
  if ! "$dir/bin/$t" -seed="$seed" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
         -print_final_stats=1 -artifact_prefix="$dir/artifacts/$t/" \
         "$dir/corpus/$t" "fuzz/corpus/$t" >"$dir/$t.log" 2>&1; then
    failed+=("$t")
    # the report: the sanitizer's or libFuzzer's message and the stack
    grep -n -m1 -E "^==[0-9]+==ERROR|runtime error|ERROR: libFuzzer|invariant violated|deadly signal|uncaught exception" "$dir/$t.log" >&2 || true
    tail -n 60 "$dir/$t.log" >&2
  else
    { grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$dir/$t.log" || true; } |
      tr -s ' \n' ' ' | sed "s/^/fuzz.sh: $t: /;s/ $/\n/" >&2
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs in $dir/artifacts/, logs in $dir/*.log)" >&2
  exit 1
fi
echo "fuzz.sh: no findings"
