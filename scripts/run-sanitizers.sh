#!/usr/bin/env bash
# The second CI step (docs/reliability.md): the whole test suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC) in build-sanitize, run through ctest with leak detection.
# -O1 -g1 keeps the build inside CI's budget on 2 cores (docs/reliability.md has the times).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${BUBBLES_SANITIZE_BUILD:-build-sanitize}
bash scripts/install-deps.sh
start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DBUBBLES_BUILD_BENCH=OFF -DBUBBLES_PYTHON=OFF -DBUBBLES_PARAVIEW=OFF >/dev/null
cmake --build "$build" -j"${JOBS:-2}"
built=$(date +%s)
echo "sanitizer build: $((built - start)) s"

# Any report fails the test that caused it: ASan errors and leaks abort with a non-zero exit,
# UBSan halts on its first finding. The options reach the `bubbles` processes the tests start.
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The two tests that open a real GLFW window under Xvfb run without leak detection: Mesa's GLX
# driver leaks 112 bytes in 2 allocations from a module it has unloaded by exit, so LeakSanitizer
# can neither name nor suppress them (its stack ends in "<unknown module>"). Address and UB
# checks stay on for them.
window_test='WindowPlaysStepsOnKeysAndScreenshotsDiffer|WindowShowsARunsOutputAndTheScreenshotKeyWritesIt'
# The three smoothness-statistics tests (medians over thousands of random cells) run in the
# test command only: here they would repeat, 10 to 15 times slower, the code paths that the
# containment sweeps (2,500 random cells of every kind, kept here) already run under the
# sanitizers, and they were 1,091 of the step's 2,868 test-seconds (docs/reliability.md).
statistics_test='Smoothness.DefaultBubblesHoldTheirLevelsOver2000CellsOfEachKind|Smoothness.DefaultIsSmootherThanTheFinishingAlone|AdaptiveRefine.IsSmootherThanUniformAndHoldsTheLevelsOfDocsFairing'
ctest --test-dir "$build" --output-on-failure -j2 -E "$window_test|$statistics_test"
ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" \
  ctest --test-dir "$build" --output-on-failure -R "$window_test"
echo "sanitizer tests: $(($(date +%s) - built)) s"
