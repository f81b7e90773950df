#!/usr/bin/env bash
# The initial-state study (issue 10, docs/VALIDATION.md "Initial state"): dry tension tests
# and the 10 x 10 mm permeability against the bonding stress and against the notch size,
# on seeds 111-115 (not used by any earlier study), both strain rates.
#
# Usage: bench/initial_state_study.sh [BUILD_DIR] [OUT_DIR]
#   (defaults: build, bench/results/initial_state)
# Environment:
#   STRESSES          bonding stresses in MPa (default "0 1 2 5 10 15 20"; 0 = stress_free)
#   SEEDS             (default "111 112 113 114 115")
#   RATES             (default "0.01 1.0")
#   NOTCHES           notch sizes in particles for the notch series (default "1 4 8"; the
#                     depth notch, 2.5 mm deep, is the stress series itself)
#   NOTCH_STRESS      bonding stress of the notch series (default: the shipped default)
#   JOBS              runs at a time (default: nproc)
# Finished runs (their JSON exists) are skipped, so an interrupted study resumes. The
# tables: bench/tabulate_initial_state.py OUT_DIR.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-$root/bench/results/initial_state}"
stresses="${STRESSES:-0 1 2 5 10 15 20}"
seeds="${SEEDS:-111 112 113 114 115}"
rates="${RATES:-0.01 1.0}"
notches="${NOTCHES-1 4 8}"
default_stress="$("$porodem" run --help | grep -A1 -- '--bonding_stress_mpa' | sed -n 's/.*default \([0-9.e+-]*\) MPa.*/\1/p' | head -1)"
notch_stress="${NOTCH_STRESS:-${default_stress:-0}}"

state_flags() {  # bonding stress in MPa -> flags
  if [[ "$1" == "0" ]]; then echo "--initial_state stress_free --bonding_stress_mpa 0"
  else echo "--initial_state residual --bonding_stress_mpa $1"; fi
}

jobs_file="$out/jobs.txt"
: > "$jobs_file"
for s in $stresses; do
  for seed in $seeds; do
    for rate in $rates; do
      # The study's stress series is on the depth notch (2.5 mm x 1.4 mm), the default when it ran.
      echo "tension_s${s}_seed${seed}_rate${rate}|run --seed $seed --strain_rate_per_s $rate --notch_particles 0 $(state_flags "$s")" >> "$jobs_file"
    done
    for nd in 2.5 0; do
      echo "perm_s${s}_seed${seed}_notch${nd}|permeability --width_mm 10 --height_mm 10 --notch_depth_mm $nd --seed $seed $(state_flags "$s")" >> "$jobs_file"
    done
  done
done
for n in $notches; do
  for seed in $seeds; do
    for rate in $rates; do
      echo "notch${n}_s${notch_stress}_seed${seed}_rate${rate}|run --seed $seed --strain_rate_per_s $rate --notch_particles $n $(state_flags "$notch_stress")" >> "$jobs_file"
    done
  done
done

run_one() {
  local name="${1%%|*}" args="${1#*|}"
  [[ -s "$out/$name.json" ]] && return 0
  local extra=""
  [[ "$args" == run* ]] && extra="--out $out/$name.h5"
  # shellcheck disable=SC2086
  if "$porodem" $args $extra --json > "$out/$name.json.part" 2> "$out/$name.log"; then
    mv "$out/$name.json.part" "$out/$name.json"
    rm -f "$out/$name.h5" "$out/$name.xdmf"
    echo "done $name" >&2
  else
    echo "FAILED $name: $(tail -1 "$out/$name.log")" >&2
  fi
}
export -f run_one
export out porodem
xargs -P "${JOBS:-$(nproc)}" -I{} bash -c 'run_one "$@"' _ {} < "$jobs_file"
echo "tables: python3 $root/bench/tabulate_initial_state.py $out" >&2
