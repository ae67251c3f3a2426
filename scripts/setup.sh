#!/usr/bin/env bash
# Set up granstudy on Debian 12: install the Debian packages it needs (as root,
# only those missing), then configure and build an optimized build in build/.
#   scripts/setup.sh               core packages + build
#   scripts/setup.sh --with-lammps also LAMMPS, for granstudy-bench's comparison
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake make git libtbb-dev libeigen3-dev libsqlite3-dev sqlite3 nlohmann-json3-dev libgtest-dev libboost-math-dev
          gnuplot-nox fonts-dejavu-core python3
          chromium-headless-shell  # the report's page opened in a real browser (tests/report_browser.sh)
          slurmctld slurmd slurm-client)  # Slurm: the test suite starts a one-node cluster (tests/slurm_array.sh)
if [[ "${1:-}" == "--with-lammps" ]]; then packages+=(lammps); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]} (apt; a few minutes on a fresh machine)" >&2
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
echo "setup: configuring build/ (CMake, Release)" >&2
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
echo "setup: building on $jobs cores (about 6 minutes on 2 from clean; a line a minute)" >&2
cmake --build build -j"$jobs" > build/setup-build.log 2>&1 &
build_pid=$!
started=$SECONDS
while kill -0 "$build_pid" 2>/dev/null; do
  sleep 5
  if (( (SECONDS - started) % 60 < 5 && SECONDS - started >= 55 )); then
    echo "setup: still building ($(( (SECONDS - started) / 60 )) min; $(grep -c 'Building CXX' build/setup-build.log) files compiled)" >&2
  fi
done
if ! wait "$build_pid"; then
  tail -30 build/setup-build.log >&2
  echo "setup: the build failed (build/setup-build.log)" >&2
  exit 1
fi
echo "setup: built build/granstudy" >&2
