#!/usr/bin/env bash
# Bounded libFuzzer runs over the scene loader and the result reader (docs/reliability.md).
#   scripts/fuzz.sh [SECONDS]     each target for SECONDS (default 60), in build-fuzz
# Builds the core library and the two fuzzers with clang, libFuzzer, ASan and UBSan (nothing
# else: no tests, no GUI), makes the seed corpus from the bundled scenes (fuzz/make_corpus.sh),
# then runs each target with a 2 s per-input timeout, a 2 GiB memory limit and no single
# allocation above 1 GiB. A crash, a hang, a leak or a runaway allocation fails the run; the
# input is left in build-fuzz/fuzz-artifacts/ (copy it to fuzz/regressions/KIND/ and fix what it
# found). Longer runs by hand: scripts/fuzz.sh 3600.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
dir=build-fuzz
jobs="${REGRASP_JOBS:-$(nproc)}"

cmake -S . -B "$dir" -G Ninja \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all -D_GLIBCXX_ASSERTIONS" \
  -DREGRASP_SANITIZE=address,undefined -DREGRASP_FUZZ=ON \
  -DREGRASP_BUILD_TESTS=OFF -DREGRASP_BUILD_GUI=OFF -DREGRASP_BUILD_BENCHMARKS=OFF -DREGRASP_WITH_OMPL=OFF >/dev/null
start=$SECONDS
cmake --build "$dir" -j "$jobs" --target fuzz_scene fuzz_result
echo "fuzz.sh: built the fuzzers in $((SECONDS - start)) s"

corpus="$dir/fuzz-corpus"
artifacts="$dir/fuzz-artifacts"
mkdir -p "$artifacts"
regrasp=""
[ -x build/bin/regrasp ] && regrasp=build/bin/regrasp  # the Release build, when there is one
bash fuzz/make_corpus.sh "$corpus" $regrasp

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
status=0
for target in scene result; do
  dict=()
  [ -f "fuzz/$target.dict" ] && dict=(-dict="fuzz/$target.dict")
  # New inputs go to a scratch corpus; the seeds stay as they are.
  work="$corpus/$target-work"
  mkdir -p "$work"
  echo "fuzz.sh: fuzz_$target for $seconds s"
  if ! "$dir/bin/fuzz_$target" "$work" "$corpus/$target" "${dict[@]}" \
      -max_total_time="$seconds" -timeout=2 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$target-" \
      2> "$dir/fuzz_$target.log"; then
    status=1
    echo "fuzz.sh: fuzz_$target FAILED; the input is in $artifacts/:" >&2
    ls "$artifacts" >&2
  fi
  tail -n 14 "$dir/fuzz_$target.log" | grep -E '^(stat::|#[0-9]+.*DONE|==[0-9]+==|SUMMARY|Done)' || true
done
exit $status
