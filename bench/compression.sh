#!/usr/bin/env bash
# Uniaxial compression against tension (issue 22): the default 50 x 50 mm specimen, only the
# paper's constants and the model-notes defaults (no tuning), tables in docs/VALIDATION.md
# ("Uniaxial compression").
#   dry:  test compression and tension, seeds 1-5, both rates (0.01 and 1.0 1/s):
#         f_c, E (compression and tension), f_c / f_t, Poisson's ratio, zero dilatancy,
#         crack pattern.
#   wet:  test compression, sealed, saturation 0, 0.5, 1.0 and 1.0 with the liquid viscosity
#         halved, seeds 1-3, both rates: f_c change against dry, pore pressure, cavitation,
#         water drift.
#   sens: seed 1, 1.0 1/s, C and mu_c halved and doubled: what sets f_c / f_t.
#   tait: test compression, sealed, saturation 1.0 with the Tait liquid (water's measured
#         bulk modulus, 2.2 GPa, against Peng-Robinson's 7.2 GPa): how much of the saturated
#         pore pressure and f_c change the liquid's stiffness sets (not part of "all").
# Usage: bench/compression.sh [dry|wet|sens|tait|all] [BUILD_DIR] [OUT_DIR]
#        (defaults: dry, build, BUILD_DIR/compression)
# RATES="1.0" restricts the rates; SEEDS="1 2" the seeds; RERUN=1 runs finished cases again;
# extra porodem flags in PORODEM_FLAGS (e.g. "--threads 2"). The table: python3
# bench/tabulate_compression.py OUT_DIR.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
part="${1:-dry}"
bench_dirs "${2:-}" "${3:-}" compression
rates="${RATES:-0.01 1.0}"
# A compression run reaches its softening stop near 0.3 % (1.0 1/s); 1 % bounds it.
compression_strain=1.0

run_case() {  # name, then porodem flags
  local name="$1"; shift
  [[ -s "$out/$name.json" && -z "${RERUN:-}" ]] && return 0
  echo "running $name ..." >&2
  local t0; t0=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$porodem" run "$@" ${PORODEM_FLAGS:-} --out "$out/$name.h5" --json > "$out/$name.json.part" 2> "$out/$name.log"
  mv "$out/$name.json.part" "$out/$name.json"
  echo "$name $(echo "$(date +%s.%N) - $t0" | bc) s, load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/timing.txt"
}

if [[ "$part" == dry || "$part" == all ]]; then
  for rate in $rates; do
    for seed in ${SEEDS:-1 2 3 4 5}; do
      run_case "dry_compression_seed${seed}_rate${rate}" --test compression --seed "$seed" \
        --strain_rate_per_s "$rate" --max_strain_percent "$compression_strain"
      run_case "dry_tension_seed${seed}_rate${rate}" --test tension --seed "$seed" --strain_rate_per_s "$rate"
    done
  done
fi
if [[ "$part" == wet || "$part" == all ]]; then
  for rate in $rates; do
    for seed in ${SEEDS:-1 2 3}; do
      for sat in 0.5 1.0; do
        run_case "wet_s${sat}_seed${seed}_rate${rate}" --test compression --seed "$seed" \
          --strain_rate_per_s "$rate" --max_strain_percent "$compression_strain" \
          --saturation "$sat" --boundary sealed
      done
      run_case "wet_s1.0_halfvisc_seed${seed}_rate${rate}" --test compression --seed "$seed" \
        --strain_rate_per_s "$rate" --max_strain_percent "$compression_strain" \
        --saturation 1.0 --boundary sealed --liquid_viscosity_pa_s 5.01e-4
    done
  done
fi
if [[ "$part" == sens || "$part" == all ]]; then
  # What sets f_c / f_t: seed 1 at 1.0 1/s with the contact cohesion C or the friction angle
  # mu_c halved and doubled (one at a time), compression and tension.
  for v in "cohesion_mpa 60" "cohesion_mpa 240" "friction_angle_deg 9" "friction_angle_deg 36"; do
    set -- $v
    run_case "sens_${1}_${2}_compression" --test compression --seed 1 --strain_rate_per_s 1.0 \
      --max_strain_percent "$compression_strain" --"$1" "$2"
    run_case "sens_${1}_${2}_tension" --test tension --seed 1 --strain_rate_per_s 1.0 --"$1" "$2"
  done
fi
if [[ "$part" == tait ]]; then
  for rate in $rates; do
    for seed in ${SEEDS:-1 2 3}; do
      run_case "wet_s1.0_tait_seed${seed}_rate${rate}" --test compression --seed "$seed" \
        --strain_rate_per_s "$rate" --max_strain_percent "$compression_strain" \
        --saturation 1.0 --boundary sealed --liquid_eos tait
    done
  done
fi
python3 "$root/bench/tabulate_compression.py" "$out"
