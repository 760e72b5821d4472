#!/usr/bin/env bash
# sanitize.sh asan|tsan: build and run the suite under a sanitizer, in its own build folder.
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer over the whole suite
#   tsan: ThreadSanitizer over the threaded tests (haptic loop, mailboxes, serial link,
#         frame writer, parallel experiments)
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:?usage: sanitize.sh asan|tsan}
# HAPTO_JOBS: build and test jobs (default: the number of cores)
jobs=${HAPTO_JOBS:-$(nproc 2>/dev/null || echo 2)}
case "$kind" in
  asan)
    flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
    # the whole suite: every test program, the examples, hapto and the emulator (the
    # default target, benchmarks off)
    targets=()
    filter=""
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # leaks inside assimp itself are known (scripts/lsan.supp); ours are findings
    export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
    ;;
  tsan)
    flags="-fsanitize=thread -fno-omit-frame-pointer"
    targets=(engine_tests dual_rate_tests serial_tests render_tests device_tests hapto-emulator)
    # the tests that run threads: the loop thread, the triple buffer, the pty link, the
    # frame writer, the experiments on two threads, the dual-rate engine (suites named
    # *DualRate* or *Engine*)
    filter="HapticLoop|TripleBuffer|Serial|Emulator|FrameWriter|Capture|GravityExperiment|StaticExperiment|DualRate|Engine"
    export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
    ;;
  *)
    echo "sanitize.sh: unknown kind '$kind' (asan or tsan)" >&2
    exit 2
    ;;
esac
dir=build-$kind
# warnings are errors in the normal build; sanitizer builds of libstdc++ raise false
# maybe-uninitialized warnings, so they only warn here
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAPTO_WERROR=OFF -DHAPTO_BUILD_BENCH=OFF \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$dir" -j"$jobs" --target "${targets[@]}"
else
  cmake --build "$dir" -j"$jobs"
fi
cd "$dir"
if [ -n "$filter" ]; then
  ctest --output-on-failure -j"$jobs" -R "$filter" -E "install_consumer"
else
  # the allocation-counting tests (tick_alloc_tests is built but not run) replace or count
  # operator new, which ASan owns; the minutes-long experiment and million-triangle runs,
  # the assimp test-model run (its children limit their address space, which ASan's shadow
  # memory does not fit), and the tests that hold a 1 kHz real-time pace (ASan's slowdown
  # breaks the pace, not the code) stay in the normal pass
  ctest --output-on-failure -j"$jobs" \
        -E "install_consumer|HapticTick|AllocateNothing|Experiment|GravityCompensation|EnergyBalance|MainJob|Robustness|AssimpTestModels|Million|RealTime|ThreadKeeps|StalledPhysics|SerialLink|Cli\\.Capture|Cli\\.Eval"
fi
