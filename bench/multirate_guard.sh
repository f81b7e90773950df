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
# default 20, with `--flow_between_solves BETWEEN_SOLVES` where that is set), 1 thread, and the multirate run of the first seed, the last saturation and the
# first boundary with 2 threads. A dry run has no fluid, so flow_solve_steps cannot touch it:
# its reference stands for the candidate too (a link), and it is run once, sealed. HALF_DT=1
# adds the reference at half its time step (time_step_safety 0.1), the noise floor
# (bench/compare_guard.py). REFERENCE_DIR: a folder of reference runs of the same build
# behaviour (e.g. density_scaling_guard.sh's OUT_DIR for the quasi-static rate) whose
# `unscaled` runs are linked instead of run again.
# Then bench/compare_guard.py checks issue 20's guard per rate and prints the tables.
# JOBS (default 2) one-thread runs at a time. Finished runs are kept, so it resumes.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-}" multirate_guard
bench_defaults RATES="0.01 1.0" SEEDS="1 2 3" SATS="0 0.5 1.0" BOUNDARIES="sealed drained" \
  FLOW_SOLVE_STEPS=20 BETWEEN_SOLVES= JOBS=2 HALF_DT=0 REFERENCE_DIR=
candidate_flags="--flow_solve_steps $FLOW_SOLVE_STEPS${BETWEEN_SOLVES:+ --flow_between_solves $BETWEEN_SOLVES}"
# shellcheck source=bench/guard_runs.sh
source "$root/bench/guard_runs.sh"
# shellcheck disable=SC2317  # called by guard_cases
multirate_case() {
  local ref="$REFERENCE_DIR/sat${sat}_${boundary}_seed${seed}_unscaled" ext
  if [[ "$rate" == 0.01 && -n "$REFERENCE_DIR" && -s "$ref.json" ]]; then
    for ext in json h5; do ln -sf "$ref.$ext" "$out/${base}_unscaled.$ext"; done
  else
    jobs_list=("run ${base}_unscaled $common --flow_solve_steps 1 --threads 1" "${jobs_list[@]}")
  fi
  if [[ "$sat" == 0 ]]; then
    for ext in json h5; do ln -sf "$(basename "${base}")_unscaled.$ext" "$out/${base}_multirate.$ext"; done
  else
    jobs_list+=("run ${base}_multirate $common $candidate_flags --threads 1")
  fi
  guard_half_dt "--flow_solve_steps 1 --time_step_safety 0.1 --threads 1"
}
guard_cases multirate_case "$RATES" "--density_scaling 1"
guard_run_jobs
# shellcheck disable=SC2086  # candidate_flags: several words
guard_check multirate flow_solve_steps "$candidate_flags against flow_solve_steps 1" \
  --density_scaling 1 $candidate_flags --threads 2
