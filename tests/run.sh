#!/usr/bin/env bash
# Run every PoroDEM test on a fresh Debian 12 machine: installs what is missing, builds,
# then runs the whole suite through CTest (C++ unit and end-to-end tests, browser tests).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/cmake/setup.sh" --tests
cd "$root/build"
ctest --output-on-failure -j"$(nproc)" "$@"
