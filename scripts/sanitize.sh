#!/usr/bin/env bash
# Sanitizer runs, for CI or a developer:
#   scripts/sanitize.sh address   AddressSanitizer + UndefinedBehaviorSanitizer build (build-asan/), whole test suite
#   scripts/sanitize.sh thread    ThreadSanitizer build (build-tsan/), the runner and concurrency tests
#   scripts/sanitize.sh           both
# Each builds RelWithDebInfo with GRANSTUDY_SANITIZE and fails on the first report.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}
jobs=$(nproc 2> /dev/null || echo 2)

build() {  # build DIR SANITIZER
  cmake -S . -B "$1" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANSTUDY_SANITIZE="$2" -DGRANSTUDY_BUILD_BENCH=OFF > /dev/null
  cmake --build "$1" -j"$jobs" > /dev/null
}

if [[ $mode == address || $mode == all ]]; then
  echo "sanitize: AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)" >&2
  build build-asan address
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -j"$jobs" --output-on-failure
fi
if [[ $mode == thread || $mode == all ]]; then
  echo "sanitize: ThreadSanitizer (build-tsan): the runner, its database writer and concurrent engines" >&2
  build build-tsan thread
  # oneTBB from Debian is not instrumented: its scheduler's own synchronization
  # is invisible to TSan, so reports inside libtbb are suppressed (ours are not).
  printf 'race:libtbb\nrace:tbb::detail\n' > build-tsan/tsan.supp
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$(pwd)/build-tsan/tsan.supp" \
    ctest --test-dir build-tsan -j"$jobs" --output-on-failure -R '^run\.|^Threads\.|^Database\.|^Store\.|^slurm\.'
fi
if [[ $mode != address && $mode != thread && $mode != all ]]; then
  echo "usage: scripts/sanitize.sh [address|thread]" >&2
  exit 2
fi
echo "sanitize: $mode: no report" >&2
