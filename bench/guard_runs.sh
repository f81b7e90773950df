# shellcheck shell=bash
# Sourced by the guard scripts (fluid_scheme_guard.sh, density_scaling_guard.sh,
# multirate_guard.sh, code_guard.sh), after bench_env.sh, with `build` and `out` set: a
# private copy of the binary, so that a rebuild during the runs changes nothing, and
# `run NAME FLAGS...`, which keeps OUT/NAME.{json,h5,log} and skips a run whose JSON exists,
# so that a guard resumes. For the guards over rate x boundary x saturation x seed
# (density_scaling_guard.sh, multirate_guard.sh, code_guard.sh) also their case loop,
# `guard_cases`, `guard_run_jobs`, the two-thread run `guard_t2` and `guard_check`.
bin="$out/porodem"
# shellcheck disable=SC2154  # build: set by the sourcing script
# Copied beside and renamed over, so that a run still using the old copy keeps it.
cp "$build/porodem" "$bin.new" && mv "$bin.new" "$bin"

run() {  # name, flags...
  local name="$1"; shift
  [[ -s "$out/$name.json" ]] && return 0
  "$bin" run "$@" --json --out "$out/$name.h5" >"$out/$name.json.part" 2>"$out/$name.log" &&
    mv "$out/$name.json.part" "$out/$name.json"
}
export -f run; export bin out

# The case layout: per_rate (default) puts a rate's runs in OUT/rateRATE/ and runs the dry
# case (saturation 0) only on the first boundary; flat (density_scaling_guard.sh, one rate)
# puts them in OUT/ and runs every saturation on every boundary.
guard_layout=per_rate

# guard_cases CASE_FN RATES [FLAGS]: for each rate of RATES, boundary of $BOUNDARIES,
# saturation of $SATS and seed of $SEEDS, sets rate, boundary, sat, seed, base (the prefix
# of the case's run names) and common ("--seed .. --strain_rate_per_s .. --saturation ..
# --boundary .." then FLAGS) and calls CASE_FN, which adds its runs to jobs_list (emptied
# first) as `run NAME FLAGS...` lines. Also sets first_boundary, last_sat and first_seed.
guard_cases() {
  local fn="$1" flags="${3:-}" prefix=""
  guard_rates="$2"
  first_boundary="${BOUNDARIES%% *}"
  last_sat="${SATS##* }"
  first_seed="${SEEDS%% *}"
  jobs_list=()
  for rate in $guard_rates; do
    if [[ "$guard_layout" == per_rate ]]; then
      prefix="rate$rate/"
      mkdir -p "$out/rate$rate"
    fi
    for boundary in $BOUNDARIES; do
      for sat in $SATS; do
        [[ "$guard_layout" == per_rate && "$sat" == 0 && "$boundary" != "$first_boundary" ]] && continue
        # shellcheck disable=SC2034  # base, common: read by CASE_FN
        for seed in $SEEDS; do
          base="${prefix}sat${sat}_${boundary}_seed${seed}"
          common="--seed $seed --strain_rate_per_s $rate --saturation $sat --boundary $boundary${flags:+ $flags}"
          "$fn"
        done
      done
    done
  done
}

# guard_half_dt FLAGS [PREFIX]: with HALF_DT=1, the case's reference at half its time step
# (FLAGS after $common, with --time_step_safety 0.1), the noise floor of compare_guard.py:
# the job `PREFIXrun BASE_unscaled_half ...` (PREFIX e.g. "bin=OTHER_BINARY ").
guard_half_dt() {
  [[ "$HALF_DT" == 1 ]] && jobs_list+=("${2:-}run ${base}_unscaled_half $common $1")
  return 0
}

guard_run_jobs() {  # jobs_list, JOBS at a time
  printf '%s\n' "${jobs_list[@]}" | xargs -P "$JOBS" -I{} bash -c '{}'
}

# guard_t2 RATE NAME FLAGS...: the run NAME (after the case prefix) of the first seed, the
# last saturation and the first boundary at RATE, with FLAGS (e.g. --threads 2).
guard_t2() {
  local rate="$1" name="$2" prefix=""; shift 2
  [[ "$guard_layout" == per_rate ]] && prefix="rate$rate/"
  run "${prefix}sat${last_sat}_${first_boundary}_seed${first_seed}_$name" --seed "$first_seed" \
    --strain_rate_per_s "$rate" --saturation "$last_sat" --boundary "$first_boundary" "$@"
}

# guard_check CANDIDATE KEY TITLE T2_FLAGS...: per rate of guard_cases, the candidate's
# two-thread run (guard_t2 RATE CANDIDATE_t2 T2_FLAGS...), then bench/compare_guard.py on
# the rate's runs with CANDIDATE's column and KEY (per_rate: under "## strain rate RATE 1/s,
# TITLE"). Returns 1 when a check failed.
guard_check() {
  local candidate="$1" key="$2" title="$3" rate status=0; shift 3
  for rate in $guard_rates; do
    guard_t2 "$rate" "${candidate}_t2" "$@"
    if [[ "$guard_layout" == per_rate ]]; then
      echo "## strain rate $rate 1/s, $title"
      python3 "$root/bench/compare_guard.py" "$out/rate$rate" "$candidate" "$key" || status=1
    else
      python3 "$root/bench/compare_guard.py" "$out" "$candidate" "$key" || status=1
    fi
  done
  return "$status"
}
