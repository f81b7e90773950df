#!/usr/bin/env bash
# Faster must give the same answer, for a change of the code rather than of a setting
# (issue 20, lever 4: the pore geometry evaluated pore by pore): the binary of the commit
# before (`unscaled`, the reference) against this build (`candidate`), the same inputs.
#
#   bench/code_guard.sh REFERENCE_PORODEM [BUILD_DIR] [OUT_DIR]   # OUT_DIR default BUILD_DIR/code_guard
#
# For each rate (RATES, default "1.0"), boundary (BOUNDARIES, "sealed drained"), saturation
# (SATS, "0 0.5 1.0") and seed (SEEDS, "1 2 3") it runs `porodem run` with both binaries,
# 1 thread, and with HALF_DT=1 (default) the reference at half its time step
# (time_step_safety 0.1), the noise floor; the candidate of the first case also on 2 threads
# (bit-identical to 1). A dry run is run once, sealed. Then
# bench/compare_guard.py checks issue 20's guard per rate and prints the tables, with KEY
# (default fluid_pore_evaluations) as the candidate's column. JOBS (default 2) runs at a
# time; finished runs are kept, so it resumes.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
reference="${1:?usage: bench/code_guard.sh REFERENCE_PORODEM [BUILD_DIR] [OUT_DIR]}"
build="${2:-$root/build}"
top="${3:-$build/code_guard}"
RATES="${RATES:-1.0}"
SEEDS="${SEEDS:-1 2 3}"
SATS="${SATS:-0 0.5 1.0}"
BOUNDARIES="${BOUNDARIES:-sealed drained}"
JOBS="${JOBS:-2}"
HALF_DT="${HALF_DT:-1}"
KEY="${KEY:-fluid_pore_evaluations}"
mkdir -p "$top"
out="$top"
# shellcheck source=bench/guard_runs.sh
source "$root/bench/guard_runs.sh"
cp "$reference" "$out/porodem_reference.new" && mv "$out/porodem_reference.new" "$out/porodem_reference"
first_boundary="${BOUNDARIES%% *}"
jobs_list=()
for rate in $RATES; do
  mkdir -p "$top/rate$rate"
  for boundary in $BOUNDARIES; do
    for sat in $SATS; do
      [[ "$sat" == 0 && "$boundary" != "$first_boundary" ]] && continue
      for seed in $SEEDS; do
        base="rate$rate/sat${sat}_${boundary}_seed${seed}"
        common="--seed $seed --strain_rate_per_s $rate --saturation $sat --boundary $boundary --threads 1"
        jobs_list+=("bin=$out/porodem_reference run ${base}_unscaled $common")
        jobs_list+=("run ${base}_candidate $common")
        [[ "$HALF_DT" == 1 ]] &&
          jobs_list+=("bin=$out/porodem_reference run ${base}_unscaled_half $common --time_step_safety 0.1")
      done
    done
  done
done
printf '%s\n' "${jobs_list[@]}" | xargs -P "$JOBS" -I{} bash -c '{}'
status=0
last_sat="${SATS##* }"
first_seed="${SEEDS%% *}"
for rate in $RATES; do
  run "rate$rate/sat${last_sat}_${first_boundary}_seed${first_seed}_candidate_t2" --seed "$first_seed" \
    --strain_rate_per_s "$rate" --saturation "$last_sat" --boundary "$first_boundary" --threads 2
  echo "## strain rate $rate 1/s, this build against $reference"
  python3 "$root/bench/compare_guard.py" "$top/rate$rate" candidate "$KEY" || status=1
done
exit "$status"
