#!/usr/bin/env bash
# Faster must give the same answer (issue 20, lever 1): quasi-static runs with the auto
# density scaling against the unscaled runs of today's default (implicit fluid scheme).
#
#   bench/density_scaling_guard.sh [BUILD_DIR] [OUT_DIR]   # default build, BUILD_DIR/density_scaling_guard
#
# For each seed (SEEDS, default 1 2 3), saturation (SATS, default 0 0.5 1.0) and boundary
# (BOUNDARIES, default sealed) at 0.01 1/s it runs `porodem run` with density_scaling 1 and
# auto (1 thread), and the auto run of the first seed and the last saturation with 2 threads;
# with HALF_DT=1 (default) also the unscaled run at half its time step (time_step_safety 0.1),
# the noise floor: a check also passes where the auto run differs from the reference by no
# more than the reference's own dt/2 run does (seed 3's f_t flips by 15 % at dt/2).
# Then bench/compare_guard.py checks issue 20's guard: mean f_t within 1 %, E
# within 2 %, strain at peak within 3 %, the wet-minus-dry f_t difference within 1 point,
# the share of breaks near mid-height within 0.1, the mean pore pressure within 2 % of its
# range at every recorded strain up to the peak, water drift below 1e-12, 1 and 2 threads
# bit-identical; and prints the step counts and wall times. Exits 1 when a check fails.
# JOBS (default 2) one-thread runs at a time, the two-thread run alone afterwards. Finished
# runs are kept, so it resumes.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-}" density_scaling_guard
bench_defaults SEEDS="1 2 3" SATS="0 0.5 1.0" BOUNDARIES=sealed JOBS=2 HALF_DT=1
# shellcheck source=bench/guard_runs.sh
source "$root/bench/guard_runs.sh"
# shellcheck disable=SC2317  # called by guard_cases
density_case() {
  # The unscaled runs first: they are the long ones.
  jobs_list=("run ${base}_unscaled $common --density_scaling 1 --threads 1" "${jobs_list[@]}")
  jobs_list+=("run ${base}_auto $common --density_scaling auto --threads 1")
  guard_half_dt "--density_scaling 1 --time_step_safety 0.1 --threads 1"
}
guard_layout=flat
guard_cases density_case 0.01
guard_run_jobs
guard_check auto density_scaling "" --density_scaling auto --threads 2
