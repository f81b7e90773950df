#!/usr/bin/env bash
# DEM step benchmark (issue 2): the dry dynamic ~1600-particle tension test on one thread
# (us/step, ns/particle-step, median of 5), bare-step scaling from 1,600 to 100,000
# particles on one thread, and 1 vs 2 threads at 25,000 particles.
# Usage: bench/dem.sh [BUILD_DIR]   (default: build; needs the porodem and dem_step_bench targets)
# Specimens are generated once with `porodem specimen` and cached in BUILD_DIR/bench/specimens.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_build "${1:-}"
bench="$build/bench/dem_step_bench"
cache="$build/bench/specimens"
mkdir -p "$cache"
[[ -x "$bench" ]] || { echo "missing $bench: cmake --build $build --target porodem dem_step_bench" >&2; exit 2; }

specimen() {  # size_mm -> cached CSV path (seed 1, default specimen parameters otherwise)
  local size="$1" csv="$cache/seed1_${1}mm.csv"
  if [[ ! -s "$csv" ]]; then
    echo "generating ${size} x ${size} mm specimen ..." >&2
    "$porodem" specimen --seed 1 --width_mm "$size" --height_mm "$size" --out "$csv" >&2
  fi
  echo "$csv"
}

echo "# full dry dynamic run, 50 x 50 mm, 1 thread, median of 5"
"$bench" run "$(specimen 50)" 50 50 5
echo "# bare steps, 1 thread: 1,600 -> 100,000 particles"
for size in 50 100 200 400; do
  "$bench" steps "$(specimen "$size")" "$size" "$size" 1 5
done
echo "# bare steps at about 25,000 particles: 1 vs 2 threads"
"$bench" steps "$(specimen 200)" 200 200 1 5
"$bench" steps "$(specimen 200)" 200 200 2 5
