#!/usr/bin/env bash
# Builds the libFuzzer harnesses of test/fuzz with clang (-fsanitize=fuzzer,address,undefined,
# in build/fuzz) and runs each for SECONDS (default 60), one after the other.
#
#   scripts/fuzz.sh [SECONDS] [HARNESS...]        e.g. nice taskset -c 0 scripts/fuzz.sh 600
#
# Each harness starts from its seed corpus test/fuzz/corpus/<name>/ (read only) and grows a work
# corpus in build/fuzz/corpus/<name>/; crashes, leaks and hangs (> 10 s an input) are written to
# build/fuzz/artifacts/<name>/, logs to build/fuzz/logs/<name>.log. A finding belongs, once
# fixed, in the seed corpus, where ctest replays it (fuzz_corpus.<name>). Exit status 1 if any
# harness found something. Needs clang (apt-get install clang); CI does not run this.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

seconds="${1:-60}"
shift || true
all=(map_file haptic_file terrain_state world_yaml replay_csv depth_cloud bumper_reading)
if [[ $# -gt 0 ]]; then harnesses=("$@"); else harnesses=("${all[@]}"); fi

build=build/fuzz
cmake -S . -B "$build" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" -DBUILD_SHARED_LIBS=OFF \
  -DHAPTIC_EXPLORATION_SANITIZE=ON -DHAPTIC_EXPLORATION_BUILD_FUZZERS=ON \
  -DHAPTIC_EXPLORATION_BUILD_SIM=OFF -DHAPTIC_EXPLORATION_BUILD_TOOLS=OFF \
  -DHAPTIC_EXPLORATION_BUILD_TESTS=OFF -DHAPTIC_EXPLORATION_BUILD_BENCH=OFF >/dev/null
targets=()
for name in "${harnesses[@]}"; do targets+=("fuzz_$name"); done
cmake --build "$build" -j"${FUZZ_JOBS:-1}" --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$build/logs"
status=0
for name in "${harnesses[@]}"; do
  corpus="$build/corpus/$name"
  artifacts="$build/artifacts/$name"
  mkdir -p "$corpus" "$artifacts"
  log="$build/logs/$name.log"
  echo "== $name: ${seconds} s" >&2
  # -fork would run on more cores; one process keeps the run on the core it was given.
  if "$build/fuzz/fuzz_$name" "$corpus" "test/fuzz/corpus/$name" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -artifact_prefix="$artifacts/" -print_final_stats=1 >"$log" 2>&1; then
    result=ok
  else
    result=FINDING
    status=1
  fi
  summary="$(grep -E '^#[0-9]+.*(DONE|cov:)' "$log" | tail -n 1 || true)"
  execs="$(grep -E 'stat::number_of_executed_units' "$log" | awk '{print $2}' || true)"
  echo "$name: $result, executions ${execs:-?}, last status: ${summary:-none}" >&2
done
exit "$status"
