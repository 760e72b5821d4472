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
    # -O1 and line tables only: the instrumented build compiles in half the time of -O2 -g,
    # and the reports still give file and line
    opt="-O1 -g1"
    # the whole suite: every test program, the examples, hapto and the emulator (the
    # default target, benchmarks off)
    targets=()
    filter=""
    exclude=""
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # leaks inside assimp itself are known (scripts/lsan.supp); ours are findings
    export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
    ;;
  tsan)
    flags="-fsanitize=thread -fno-omit-frame-pointer"
    opt="-O2 -g1"
    targets=(core_tests engine_tests dual_rate_tests serial_tests engine_link_tests render_tests
             hapto-emulator example_capture)
    # the tests that run threads: parallel_for (the experiments' and sweeps' runner), the
    # loop thread, the triple buffer, the pty link, the frame writer, the dual-rate engine
    # (suites named *DualRate* or *Engine*)
    filter="ParallelFor|HapticLoop|TripleBuffer|Serial|Emulator|FrameWriter|Capture|DualRate|Engine"
    # left out: the tests that hold a 1 kHz real-time pace (the simulated device's plant runs
    # slower than real time under TSan, so the pace breaks, not the code; the same for the
    # emulator's 1 kHz stream and `hapto run` over it, whose threads the other serial and
    # engine-link tests run), and the minute of simulated time of the grasped body (the
    # other dual-rate tests run the same threads). The experiments run their jobs through
    # parallel_for, which ParallelFor.* runs here (the gravity experiment took 100 s of this
    # pass for the same workers)
    exclude="install_|ThreadKeeps|RealTimeRun|StreamsAt1kHz|HaptoRunDrives|GraspedBodyEnergy"
    # races inside Mesa's llvmpipe (not instrumented) are not ours (scripts/tsan.supp)
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp"
    ;;
  *)
    echo "sanitize.sh: unknown kind '$kind' (asan or tsan)" >&2
    exit 2
    ;;
esac
dir=build-$kind
# warnings are errors in the normal build; sanitizer builds of libstdc++ raise false
# maybe-uninitialized warnings, so they only warn here. The Python module is left out: an
# instrumented extension cannot load into the uninstrumented python3 (the sanitizer's
# runtime must come first); the C++ it binds is what these builds test.
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAPTO_WERROR=OFF -DHAPTO_BUILD_BENCH=OFF \
      -DHAPTO_WITH_PYTHON=OFF \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt -DNDEBUG" \
      -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$dir" -j"$jobs" --target "${targets[@]}"
else
  cmake --build "$dir" -j"$jobs"
fi
cd "$dir"
if [ -n "$filter" ]; then
  ctest --output-on-failure -j"$jobs" -R "$filter" -E "$exclude"
else
  # the allocation-counting tests (tick_alloc_tests is built but not run) replace malloc,
  # which ASan owns; the minutes-long experiment and million-triangle runs,
  # the assimp test-model run (its children limit their address space, which ASan's shadow
  # memory does not fit), and the tests that hold a 1 kHz real-time pace (ASan's slowdown
  # breaks the pace, not the code: the simulated plant's, the emulator's stream and
  # `hapto run` over it) stay in the normal pass, and so do the minute of
  # simulated time of the grasped body and the delta-axes passivity sweep (3 and 2 minutes
  # here; shorter dual-rate and passivity tests run the same code), the 315-frame capture
  # of the peg scene (the shorter capture tests run the same path), the install tests
  # (an instrumented install cannot link an uninstrumented consumer), and the live view in
  # a real window (a real-time run driven through Xvfb, one or two devices; X11's and
  # GLFW's process-lifetime allocations have no leak suppressions yet, and the two-device
  # view ran its haptic loops at 15 Hz here: the refusal without a display does run).
  # And five that are 20-40x slower here and whose code shorter tests run under ASan: every
  # report's awkward paths (290 s; the other Outputs.* write the same files), every device
  # model (90 s; the other DeviceSafety.*), the wall scene's passivity bench (87 s; the
  # loop passivity test), the Hertz indentations (65 s; the FEM's beam, patch and body
  # tests) and the assembly example (42 s; the other examples); and the soft-haptics hold
  # at four depths and the slide compared with the plain coupling (8 s each in the normal
  # pass; the dented-surface and fingertip-slide tests run the same coupling here), and the
  # soft stability sweeps (15-30 s each in the normal pass, 4.5 s of delta and FEM a run;
  # the soft-haptics tests run the same loop and coupling here), and the palpation scans,
  # the 3 x 3 command test's and the example's presses (1-3 minutes each in the normal
  # pass: up to 130 presses, 7,000 soft steps; the refusals run here, and the
  # soft-haptics tests the same loop and coupling), and five soft tests of 45-105 s here
  # whose paths shorter ones run under ASan: the virtual-time recording of the block (the
  # frozen-mid-press recording replays a soft scene, the corrupt-recording test reads its
  # records), the block dropped on a box (the block resting on a closed mesh), the capture's
  # run summary (the capture's dented frames), the organ resting on its tray and the hand's
  # Boussinesq dent (the soft-contact and soft-haptics tests step and load the same bodies)
  ctest --output-on-failure -j"$jobs" \
        -E "PalpationFinds|SoftHaptics\\.AVirtualTimeRecordingOfTheBlock|SoftContact\\.ABlockDroppedOnABox|CaptureSoft\\.TheRunSummary|SceneSoft\\.AnOrganHeldByNothing|SoftRuntime\\.TheHandDentsTheBlock|PalpateCommand\\.Writes|Example\\.Palpation|Outputs\\.EveryReport|DeviceSafety\\.EveryAcceptedDeviceModel|PassivityScene\\.WallScene|SoftHertz|SoftHaptics\\.HeldAtADepth|SoftHaptics\\.ASlowSlide|SoftStability|Example\\.Assembly|View\\.ThePointer|View\\.ATake|View\\.BothDevices|install_|HapticTick|AllocateNothing|Experiment|GravityCompensation|EnergyBalance|MainJob|Robustness|AssimpTestModels|Million|RealTime|ThreadKeeps|GraspedBodyEnergy|PassivityDevice\\.DeltaAxes|SerialLink|HaptoRunDrives|Cli\\.Capture|CapturePhysics|Cli\\.Eval"
fi
