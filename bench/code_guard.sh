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
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
reference="${1:?usage: bench/code_guard.sh REFERENCE_PORODEM [BUILD_DIR] [OUT_DIR]}"
bench_dirs "${2:-}" "${3:-}" code_guard
bench_defaults RATES=1.0 SEEDS="1 2 3" SATS="0 0.5 1.0" BOUNDARIES="sealed drained" JOBS=2 \
  HALF_DT=1 KEY=fluid_pore_evaluations
# shellcheck source=bench/guard_runs.sh
source "$root/bench/guard_runs.sh"
cp "$reference" "$out/porodem_reference.new" && mv "$out/porodem_reference.new" "$out/porodem_reference"
# shellcheck disable=SC2317  # called by guard_cases
code_case() {
  jobs_list+=("bin=$out/porodem_reference run ${base}_unscaled $common")
  jobs_list+=("run ${base}_candidate $common")
  guard_half_dt "--time_step_safety 0.1" "bin=$out/porodem_reference "
}
guard_cases code_case "$RATES" "--threads 1"
guard_run_jobs
guard_check candidate "$KEY" "this build against $reference" --threads 2
