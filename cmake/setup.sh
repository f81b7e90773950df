#!/usr/bin/env bash
# Installs the Debian 12 packages PoroDEM needs (only those missing), then configures and
# builds into build/ (Release). Used by server/start.sh and tests/run.sh; safe to re-run.
#   cmake/setup.sh            runtime + build packages
#   cmake/setup.sh --tests    also what the test suite needs (Chromium, h5py, pytest, Slurm)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(build-essential cmake git pkg-config libeigen3-dev libcgal-dev libboost-dev
          nlohmann-json3-dev libsqlite3-dev sqlite3 libhdf5-dev hdf5-tools libgtest-dev
          nodejs npm curl)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(chromium python3 python3-h5py python3-numpy python3-pytest python3-matplotlib
             python3-venv python3-pip python3-setuptools python3-wheel wrk slurmctld slurmd
             slurm-client)
fi

# A package counts as present when dpkg has it, or (for tools that may come from elsewhere,
# e.g. Node.js from NodeSource, whose package conflicts with Debian's npm) its command runs.
declare -A provides=([nodejs]=node [npm]=npm [cmake]=cmake [git]=git [curl]=curl
                     [chromium]=chromium [wrk]=wrk [python3]=python3 [sqlite3]=sqlite3)
missing=()
for p in "${packages[@]}"; do
  if [[ -n "${provides[$p]:-}" ]] && command -v "${provides[$p]}" >/dev/null 2>&1; then
    continue
  fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

build_type="${PORODEM_BUILD_TYPE:-Release}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE="$build_type" -DBUILD_TESTING=ON >/dev/null
cmake --build "$root/build" -j"$(nproc)"
