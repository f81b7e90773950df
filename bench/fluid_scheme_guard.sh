#!/usr/bin/env bash
# Faster must give the same answer: the implicit fluid step against the explicit reference.
#
#   bench/fluid_scheme_guard.sh [BUILD_DIR] [OUT_DIR]   # default build, BUILD_DIR/fluid_scheme_guard
#
# For each case (default specimen; RATES x SATS, default 0.01 and 1.0 1/s x alpha_q 1.0 and
# 0.5) and seed (SEEDS, default 1 2 3, at quasi-static rates QS_SEEDS, default 1: a run
# there takes minutes) it runs `porodem run` with fluid_scheme = explicit (1 thread),
# implicit (1 thread) and implicit (2 threads), and at HALF_RATES (default 1.0) the explicit
# one at half its fluid step (fluid_time_step_safety 0.25) as the noise floor. Then
# bench/compare_fluid_schemes.py checks:
#   the mean f_t over the seeds within 0.5 % of the explicit one (one seed's f_t moves by
#   up to about 0.7 % under round-off-sized changes: the peak is a cascade of bond breaks);
#   the mean pore pressure within 1 % of its range at every recorded strain up to the
#   peak, per seed, or within the explicit run's own change at half its step where that is
#   larger (the first cracks just before the peak; after the peak the difference is printed, not checked: the fracture is
#   chaotic, as the explicit run at half its step shows); water mass drift within 1e-12;
#   1 and 2 threads bit-identical.
# Exits 1 when a check fails. JOBS (default 2) one-thread runs at a time, then the
# two-thread runs one by one (two of them, or one beside a one-thread run, on two cores
# would oversubscribe them: every OpenMP barrier then waits for a descheduled thread and a
# run slows down tens of times). Finished runs are kept, so it resumes.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-}" fluid_scheme_guard
bench_defaults RATES="0.01 1.0" SATS="1.0 0.5" JOBS=2 SEEDS="1 2 3" QS_SEEDS=1 \
  HALF_RATES=1.0
# shellcheck source=bench/guard_runs.sh
source "$root/bench/guard_runs.sh"
jobs_list=()
threaded=()
cases=()
for rate in $RATES; do
  seeds="$SEEDS"
  awk "BEGIN { exit !($rate < 0.1) }" && seeds="$QS_SEEDS"
  for sat in $SATS; do
    for seed in $seeds; do
      base="rate${rate}_sat${sat}_seed${seed}"
      common="--seed $seed --strain_rate_per_s $rate --saturation $sat"
      jobs_list+=("run ${base}_explicit $common --fluid_scheme explicit --threads 1")
      jobs_list+=("run ${base}_implicit $common --fluid_scheme implicit --threads 1")
      threaded+=("run ${base}_implicit_t2 $common --fluid_scheme implicit --threads 2")
      [[ " $HALF_RATES " == *" $rate "* ]] &&
        jobs_list+=("run ${base}_explicit_half $common --fluid_scheme explicit --fluid_time_step_safety 0.25 --threads 1")
    done
    cases+=("rate${rate}_sat${sat}:$(echo $seeds | tr ' ' ,)")
  done
done
printf '%s\n' "${jobs_list[@]}" | xargs -P "$JOBS" -I{} bash -c '{}'
printf '%s\n' "${threaded[@]}" | xargs -P 1 -I{} bash -c '{}'
python3 "$root/bench/compare_fluid_schemes.py" "$out" "${cases[@]}"
