#!/usr/bin/env bash
# Bounded libFuzzer runs of the inputs granstudy reads from users:
#   scripts/fuzz.sh [SECONDS]    each target SECONDS (default 60)
# Targets (tests/fuzz/): study files, LAMMPS data files, checkpoints, results
# databases (edits to a copy of studies/results/fig2.db, then the report). Builds
# build-fuzz/ with clang (CXX, default clang++-14) and GRANSTUDY_SANITIZE=fuzzer
# (coverage + ASan + UBSan), starts from the committed corpus
# tests/fuzz/corpus/<target>/, and stops at the first crash, leak or hang
# (> 10 s), whose input lands in build-fuzz/crashes/<target>/: fix it, then
# copy the input into the corpus, where `fuzz.replay_<target>` (CTest) keeps it.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
CXX=${CXX:-clang++-14}
if ! command -v "$CXX" > /dev/null; then
  echo "fuzz: $CXX not found (Debian: apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANSTUDY_SANITIZE=fuzzer \
  -DGRANSTUDY_BUILD_BENCH=OFF -DGRANSTUDY_BUILD_TESTS=ON > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_study fuzz_lammps_data fuzz_lammps_dump fuzz_checkpoint fuzz_results > /dev/null
status=0
for t in study lammps_data lammps_dump checkpoint results; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
  cp tests/fuzz/corpus/$t/* "build-fuzz/corpus/$t/"
  echo "fuzz: $t for ${secs}s" >&2
  if ! build-fuzz/fuzz_$t -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="build-fuzz/crashes/$t/" "build-fuzz/corpus/$t" 2> "build-fuzz/$t.log"; then
    echo "fuzz: $t FOUND A PROBLEM: $(grep -m1 -E 'ERROR|Deadly|timeout|leak' "build-fuzz/$t.log"); input in build-fuzz/crashes/$t/" >&2
    status=1
  else
    echo "fuzz: $t: $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$t.log" | grep -o '[0-9]*$') inputs, no problem" >&2
  fi
done
exit $status
