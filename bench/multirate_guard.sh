#!/usr/bin/env bash
# Faster must give the same answer (issue 20, lever 2): runs with the multi-rate coupling
# (flow_solve_steps M) against today's runs (flow_solve_steps 1, the implicit scheme, no
# density scaling).
#
#   bench/multirate_guard.sh [BUILD_DIR] [OUT_DIR]   # default build, BUILD_DIR/multirate_guard
#
# For each rate (RATES, default "0.01 1.0"), boundary (BOUNDARIES, default "sealed drained"),
# saturation (SATS, default "0 0.5 1.0") and seed (SEEDS, default "1 2 3") it runs
# `porodem run` with flow_solve_steps 1 (`unscaled`) and M (`multirate`, M = FLOW_SOLVE_STEPS,
# default 20), 1 thread, and the multirate run of the first seed, the last saturation and the
# first boundary with 2 threads. A dry run has no fluid, so flow_solve_steps cannot touch it:
# its reference stands for the candidate too (a link), and it is run once, sealed. HALF_DT=1
# adds the reference at half its time step (time_step_safety 0.1), the noise floor
# (bench/compare_guard.py). REFERENCE_DIR: a folder of reference runs of the same build
# behaviour (e.g. density_scaling_guard.sh's OUT_DIR for the quasi-static rate) whose
# `unscaled` runs are linked instead of run again.
# Then bench/compare_guard.py checks issue 20's guard per rate and prints the tables.
# JOBS (default 2) one-thread runs at a time. Finished runs are kept, so it resumes.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
top="${2:-$build/multirate_guard}"
RATES="${RATES:-0.01 1.0}"
SEEDS="${SEEDS:-1 2 3}"
SATS="${SATS:-0 0.5 1.0}"
BOUNDARIES="${BOUNDARIES:-sealed drained}"
FLOW_SOLVE_STEPS="${FLOW_SOLVE_STEPS:-20}"
JOBS="${JOBS:-2}"
HALF_DT="${HALF_DT:-0}"
REFERENCE_DIR="${REFERENCE_DIR:-}"
mkdir -p "$top"
out="$top"
# shellcheck source=bench/guard_runs.sh
source "$root/bench/guard_runs.sh"
first_boundary="${BOUNDARIES%% *}"
last_sat="${SATS##* }"
first_seed="${SEEDS%% *}"
jobs_list=()
for rate in $RATES; do
  dir="$top/rate$rate"
  mkdir -p "$dir"
  for boundary in $BOUNDARIES; do
    for sat in $SATS; do
      [[ "$sat" == 0 && "$boundary" != "$first_boundary" ]] && continue
      for seed in $SEEDS; do
        base="rate$rate/sat${sat}_${boundary}_seed${seed}"
        common="--seed $seed --strain_rate_per_s $rate --saturation $sat --boundary $boundary --density_scaling 1"
        ref="$REFERENCE_DIR/sat${sat}_${boundary}_seed${seed}_unscaled"
        if [[ "$rate" == 0.01 && -n "$REFERENCE_DIR" && -s "$ref.json" ]]; then
          for ext in json h5; do ln -sf "$ref.$ext" "$top/${base}_unscaled.$ext"; done
        else
          jobs_list=("run ${base}_unscaled $common --flow_solve_steps 1 --threads 1" "${jobs_list[@]}")
        fi
        if [[ "$sat" == 0 ]]; then
          for ext in json h5; do ln -sf "$(basename "${base}")_unscaled.$ext" "$top/${base}_multirate.$ext"; done
        else
          jobs_list+=("run ${base}_multirate $common --flow_solve_steps $FLOW_SOLVE_STEPS --threads 1")
        fi
        [[ "$HALF_DT" == 1 ]] &&
          jobs_list+=("run ${base}_unscaled_half $common --flow_solve_steps 1 --time_step_safety 0.1 --threads 1")
      done
    done
  done
done
printf '%s\n' "${jobs_list[@]}" | xargs -P "$JOBS" -I{} bash -c '{}'
status=0
for rate in $RATES; do
  base="rate$rate/sat${last_sat}_${first_boundary}_seed${first_seed}"
  run "${base}_multirate_t2" --seed "$first_seed" --strain_rate_per_s "$rate" --saturation "$last_sat" \
    --boundary "$first_boundary" --density_scaling 1 --flow_solve_steps "$FLOW_SOLVE_STEPS" --threads 2
  echo "## strain rate $rate 1/s, flow_solve_steps $FLOW_SOLVE_STEPS against 1"
  python3 "$root/bench/compare_guard.py" "$top/rate$rate" multirate flow_solve_steps || status=1
done
exit "$status"
