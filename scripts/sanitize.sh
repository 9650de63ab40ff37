#!/usr/bin/env bash
# Sanitizer jobs (docs/reliability.md), each in a build directory of its own:
#   scripts/sanitize.sh address   AddressSanitizer + UndefinedBehaviorSanitizer: builds the core
#                                 tests (no GUI, no benchmarks) into build-asan and runs them all
#   scripts/sanitize.sh thread    ThreadSanitizer: builds the worker-thread (cancellation) and
#                                 stop-condition tests into build-tsan and runs them
# The project's compiler (GCC on Debian) builds them, as it builds everything else; the fuzzers,
# which need clang, build apart (scripts/fuzz.sh). Debug keeps assert() and Eigen's index checks,
# _GLIBCXX_ASSERTIONS the standard library's; REGRASP_SANITIZE adds -O1 -g. Any sanitizer report
# fails the run (no recovery from UB, halt on the first error). Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:?usage: scripts/sanitize.sh address|thread [ctest args]}"
shift
jobs="${REGRASP_JOBS:-$(nproc)}"

case "$mode" in
  address)
    dir=build-asan
    sanitize=address,undefined
    targets=(test_foundation test_cgcp test_connect test_manip test_reliability test_cancellation)
    # Left out, each for a reason:
    # - Determinism (and DeterminismGuard) compare runs of the same build: the Release job
    #   covers them; here they would only repeat the same planner work several times slower.
    # - ValidatorRejects.* each solve the Wall again in a fresh process (ctest runs one test per
    #   process): 100-125 s apiece here, and the 120 s limit was missed; the validator code
    #   itself runs in ManipulationPlanner.SolvesTheWallSceneWithAValidPath.
    # - test_scenes is not built here (the bundled scenes and the bench CLI: planner runs the
    #   manip tests already cover); ctest lists it as test_scenes_NOT_BUILT.
    # - AlphaZeroStillSolvesTheCageMoreSlowly compares the iterations of twelve Cage solves (six
    #   seeds, two alphas): a claim about the search, which the Release job checks; here it ran
    #   past 6 minutes. AlphaZeroStillSolves runs the alpha = 0 code paths under the sanitizers.
    tests=(-E '(Determinism|ValidatorRejects\.|AlphaZeroStillSolvesTheCageMoreSlowly|test_scenes_NOT_BUILT$)')
    ;;
  thread)
    dir=build-tsan
    sanitize=thread
    targets=(test_foundation test_cancellation)
    # StopCondition: the atomic flag shared by copies. Cancellation: solve() on a worker thread,
    # terminate() from the test thread, in the roadmap build, the anchors' connection queries,
    # mid-iteration (the worker held inside a poll until terminate(): 30-45 s each here), before
    # the start and in smoothing. (Transform and validation repeat the smoothing case's thread
    # interplay; the Release and ASan jobs run them.)
    tests=(-R '^(StopCondition\.|Cancellation\.|Wall/AfterTheGraph\.CancelsWithinTheBound/smoothing)')
    ;;
  *) echo "sanitize.sh: unknown mode '$mode' (address or thread)" >&2; exit 2 ;;
esac

cmake -S . -B "$dir" -G Ninja \
  -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all -D_GLIBCXX_ASSERTIONS" \
  -DREGRASP_SANITIZE="$sanitize" \
  -DREGRASP_BUILD_GUI=OFF -DREGRASP_BUILD_BENCHMARKS=OFF -DREGRASP_WITH_OMPL=OFF >/dev/null

start=$SECONDS
cmake --build "$dir" -j "$jobs" --target "${targets[@]}"
echo "sanitize.sh $mode: built ${targets[*]} in $((SECONDS - start)) s"

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
start=$SECONDS
(cd "$dir" && ctest --output-on-failure -j "$jobs" "${tests[@]}" "$@")
echo "sanitize.sh $mode: tests passed in $((SECONDS - start)) s"
