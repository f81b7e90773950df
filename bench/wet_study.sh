#!/usr/bin/env bash
# The paper's saturation study: alpha_q in 0, 0.3, 0.5, 0.7, 1.0 at both strain rates, plus
# the halved liquid viscosity at alpha_q = 1, for each seed and outer boundary; then the
# tables of docs/VALIDATION.md (ours beside the paper's), made by tabulate_wet_study.py.
#   bench/wet_study.sh [BUILD_DIR] [OUT_DIR]
#   env: SEEDS="1 2 3", RATES="1.0 0.01", SATS="0 0.3 0.5 0.7 1.0", HALVED_VISCOSITY=1,
#        BOUNDARIES="sealed drained", CAVITATION=on, JOBS=2,
#        FLUID_SCHEME, NOTCH_PARTICLES, FLOW_SOLVE_STEPS (each unset: the field's default,
#        which is what the tables of docs/VALIDATION.md were made with; FLUID_SCHEME=explicit
#        NOTCH_PARTICLES=0 give the tables made before issues 19 and 20),
#        SERVE=1: through `porodem serve --workers JOBS` on a fresh data folder
#        (OUT_DIR/serve-data, port SERVE_PORT, default 18123) instead of `porodem run`
#        processes, submitted as three studies (the service queues each longest job
#        first), printing the wall time from the first submission to the last job done
#        (issue 20's target: the whole study within 20 minutes); then, unless REPRODUCE=0,
#        `porodem reproduce` (the full report) on that service, whose sealed cases are the
#        study's own jobs, and bench/validation_rows.py puts its rows into docs/VALIDATION.md
# The dry run (alpha_q = 0) has no fluid, so it is run once per seed and rate and serves
# both boundaries.
# Each run is `porodem run --json` on the default 50 x 50 mm specimen; runs already in
# OUT_DIR are kept, so the script can be resumed.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-build}" "${2:-bench/results/wet_study}"  # relative to the working folder
seeds="${SEEDS:-1 2 3}"
rates="${RATES:-1.0 0.01}"
jobs="${JOBS:-2}"
sats="${SATS:-0 0.3 0.5 0.7 1.0}"
halved="${HALVED_VISCOSITY:-1}"
boundaries="${BOUNDARIES:-sealed drained}"
cavitation="${CAVITATION:-on}"
fluid_scheme="${FLUID_SCHEME:-}"
notch_particles="${NOTCH_PARTICLES:-}"
flow_solve_steps="${FLOW_SOLVE_STEPS:-}"
serve="${SERVE:-0}"
serve_port="${SERVE_PORT:-18123}"
reproduce="${REPRODUCE:-1}"
porodem="$(cd "$build" && pwd)/porodem"

cases=()
for seed in $seeds; do
  for rate in $rates; do
    for sat in $sats; do
      if [[ "$sat" == 0 ]]; then
        cases+=("$seed $rate 0 10.02e-4 sealed")
        continue
      fi
      for b in $boundaries; do cases+=("$seed $rate $sat 10.02e-4 $b"); done
    done
    if [[ "$halved" == 1 ]]; then
      for b in $boundaries; do cases+=("$seed $rate 1.0 5.01e-4 $b"); done
    fi
  done
done

if [[ "$serve" == 1 ]]; then
  # Every case as a job of the service: its fields as JSON, named as run_case names it.
  data="$out/serve-data"
  rm -rf "$data"
  "$porodem" serve --port "$serve_port" --data "$data" --workers "$jobs" >"$out/serve.log" 2>&1 &
  server=$!
  trap 'kill $server 2>/dev/null || true' EXIT
  for _ in $(seq 1 100); do
    curl -sf "http://127.0.0.1:$serve_port/healthz" >/dev/null 2>&1 && break
    sleep 0.2
  done
  # Submitted as a user would, as studies (a study is a product of axes, so three: the wet
  # cases, the halved viscosity, the dry runs), each queued by the service longest job
  # first; serve_jobs.py names every job of them by its case below.
  common="\"cavitation\": \"$cavitation\"${fluid_scheme:+, \"fluid_scheme\": \"$fluid_scheme\"}${notch_particles:+, \"notch_particles\": $notch_particles}${flow_solve_steps:+, \"flow_solve_steps\": $flow_solve_steps}"
  list() { local IFS=,; echo "[$*]"; }
  wet_sats=()
  for sat in $sats; do [[ "$sat" == 0 ]] || wet_sats+=("$sat"); done
  bounds=()
  for b in $boundaries; do bounds+=("\"$b\""); done
  axes="\"seed\": $(list $seeds), \"strain_rate_per_s\": $(list $rates)"
  {
    if (( ${#wet_sats[@]} )); then
      echo "@study {\"base\": {$common, \"liquid_viscosity_pa_s\": 10.02e-4}, \"sweep\": {$axes, \"saturation\": $(list "${wet_sats[@]}"), \"boundary\": $(list "${bounds[@]}")}}"
    fi
    if [[ "$halved" == 1 ]]; then
      echo "@study {\"base\": {$common, \"saturation\": 1.0, \"liquid_viscosity_pa_s\": 5.01e-4}, \"sweep\": {$axes, \"boundary\": $(list "${bounds[@]}")}}"
    fi
    if [[ " $sats " == *" 0 "* ]]; then
      echo "@study {\"base\": {$common, \"saturation\": 0, \"boundary\": \"sealed\", \"liquid_viscosity_pa_s\": 10.02e-4}, \"sweep\": {$axes}}"
    fi
    for c in "${cases[@]}"; do
      read -r seed rate sat mu boundary <<<"$c"
      fields="{\"seed\": $seed, \"strain_rate_per_s\": $rate, \"saturation\": $sat, \"liquid_viscosity_pa_s\": $mu, \"boundary\": \"$boundary\", \"cavitation\": \"$cavitation\"${fluid_scheme:+, \"fluid_scheme\": \"$fluid_scheme\"}${notch_particles:+, \"notch_particles\": $notch_particles}${flow_solve_steps:+, \"flow_solve_steps\": $flow_solve_steps}}"
      echo "seed${seed}_rate${rate}_sat${sat}_mu${mu}_${boundary} $fields"
    done
  } | python3 "$(dirname "$0")/serve_jobs.py" "http://127.0.0.1:$serve_port" "$out" | tee "$out/serve_wall.json"
  python3 "$(dirname "$0")/tabulate_wet_study.py" "$out"
  if [[ "$reproduce" == 1 ]]; then
    # The full reproduction on the same service: its sealed cases are the study's jobs
    # (shared, not rerun), only the permeability runs are new; its rows go into
    # docs/VALIDATION.md, so that the report and the document come from the same runs.
    "$porodem" reproduce --server "http://127.0.0.1:$serve_port" --seeds "${seeds// /,}" \
      --out "$out/reproduction"
    python3 "$(dirname "$0")/validation_rows.py" "$out/reproduction/rows.md" \
      "$(dirname "$0")/../docs/VALIDATION.md"
  fi
  exit 0
fi

run_case() {
  local seed=$1 rate=$2 sat=$3 mu=$4 boundary=$5
  local name="seed${seed}_rate${rate}_sat${sat}_mu${mu}_${boundary}"
  [[ -s "$out/$name.json" ]] && return 0
  # Only the summary is tabulated: the result file goes to a scratch path and is deleted.
  if "$porodem" run --seed "$seed" --strain_rate_per_s "$rate" --saturation "$sat" \
       --liquid_viscosity_pa_s "$mu" --boundary "$boundary" --cavitation "$cavitation" \
       ${fluid_scheme:+--fluid_scheme "$fluid_scheme"} ${notch_particles:+--notch_particles "$notch_particles"} \
       ${flow_solve_steps:+--flow_solve_steps "$flow_solve_steps"} \
       --out "$out/$name.h5" --json >"$out/$name.json.part" 2>"$out/$name.log"; then
    rm -f "$out/$name.h5" "$out/$name.xdmf"
    mv "$out/$name.json.part" "$out/$name.json"
    echo "done $name" >&2
  else
    echo "FAILED $name: $(tail -c 300 "$out/$name.log")" >&2
    rm -f "$out/$name.json.part"
  fi
}
export -f run_case
export porodem out cavitation fluid_scheme notch_particles flow_solve_steps
printf '%s\n' "${cases[@]}" | xargs -P "$jobs" -L 1 bash -c 'run_case $0 $1 $2 $3 $4'
python3 "$(dirname "$0")/tabulate_wet_study.py" "$out"
