#!/usr/bin/env bash
# Dry acceptance table (issue 2): the default 50 x 50 mm dry tension test for seeds 1, 2, 3
# at both strain rates (0.01 and 1.0 1/s), with only the paper's constants and the
# model-notes defaults (no fitting), beside the paper's figures.
# Usage: bench/dry_acceptance.sh [BUILD_DIR] [OUT_DIR]  (defaults: build, BUILD_DIR/acceptance)
# Extra porodem flags can be passed in PORODEM_FLAGS (e.g. "--threads 2"); SEEDS (default
# "1 2 3") picks other seeds, e.g. SEEDS="301 302 303 304 305", the notch rule's seeds.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-}" acceptance
command -v python3 >/dev/null || { echo "dry_acceptance.sh needs python3 for the table" >&2; exit 2; }
seeds="${SEEDS:-1 2 3}"
for rate in 0.01 1.0; do
  for seed in $seeds; do
    name="dry_seed${seed}_rate${rate}"
    [[ -s "$out/$name.json" && -z "${RERUN:-}" ]] && continue  # RERUN=1: run again
    echo "running $name ..." >&2
    # shellcheck disable=SC2086
    "$porodem" run --seed "$seed" --strain_rate_per_s "$rate" ${PORODEM_FLAGS:-} \
      --out "$out/$name.h5" --json > "$out/$name.json.part"
    mv "$out/$name.json.part" "$out/$name.json"
  done
done
python3 - "$out" "$root" "$seeds" <<'PY'
import json, pathlib, statistics, sys
out = pathlib.Path(sys.argv[1])
rows = []
for rate in ("0.01", "1.0"):
    for seed in [int(x) for x in sys.argv[3].split()]:
        j = json.loads((out / f"dry_seed{seed}_rate{rate}.json").read_text())
        rows.append((rate, seed, j))
head = ("rate 1/s", "seed", "f_t MPa", "E GPa (gauge)", "E GPa (boundary)", "eps_peak %",
        "damage onset %", "broken@peak %", "strong@peak %", "breaks mid %", "single macro-crack",
        "tortuosity", "shear", "particles", "bonds", "Z", "void %", "steps", "wall s", "stop")
print("| " + " | ".join(head) + " |")
print("|" + "---|" * len(head))
for rate, seed, j in rows:
    x = j
    print("| " + " | ".join([
        rate, str(seed), f"{x['tensile_strength_mpa']:.3f}", f"{x['elastic_modulus_gpa']:.2f}",
        f"{x['elastic_modulus_boundary_gpa']:.2f}", f"{x['strain_at_peak_percent']:.4f}",
        f"{x['damage_onset_strain_percent']:.4f}", f"{100 * x['broken_fraction_at_peak']:.2f}",
        f"{100 * x['broken_fraction_at_peak_strong']:.2f}",
        f"{100 * x['breaks_near_mid_height_fraction']:.0f}",
        "yes" if x['single_macro_crack'] else "no", f"{x['macro_crack_tortuosity']:.3f}",
        str(x['breaks_shear']),
        str(x['particles']), str(x['bonds']), f"{x['coordination_number']:.2f}",
        f"{100 * x['achieved_porosity']:.2f}", str(x['steps']), f"{x['wall_s']:.1f}",
        x['stop_reason']]) + " |")
for rate in ("0.01", "1.0"):
    sel = [j for r, _, j in rows if r == rate]
    m = lambda k: statistics.mean(j[k] for j in sel)
    s = lambda k: statistics.stdev(j[k] for j in sel)
    single = sum(bool(j['single_macro_crack']) for j in sel)
    print(f"| {rate} | mean ± sd | {m('tensile_strength_mpa'):.2f} ± {s('tensile_strength_mpa'):.2f} | "
          f"{m('elastic_modulus_gpa'):.1f} ± {s('elastic_modulus_gpa'):.1f} | "
          f"{m('elastic_modulus_boundary_gpa'):.1f} ± {s('elastic_modulus_boundary_gpa'):.1f} | "
          f"{m('strain_at_peak_percent'):.4f} | {m('damage_onset_strain_percent'):.4f} | "
          f"{100 * m('broken_fraction_at_peak'):.2f} | "
          f"{100 * m('broken_fraction_at_peak_strong'):.2f} | "
          f"{100 * m('breaks_near_mid_height_fraction'):.0f} | {single}/{len(sel)} | "
          f"{m('macro_crack_tortuosity'):.3f} | | | | | | | | |")
paper = json.loads((pathlib.Path(sys.argv[2]) / "docs/paper_reference.json").read_text())["dry"]
r = lambda k: (f"{paper[k]['min']}-{paper[k]['max']}" if "min" in paper[k] else str(paper[k]["value"]))
print(f"| paper | | {r('tensile_strength_mpa')} | {r('elastic_modulus_gpa')} | | "
      f"{r('strain_at_peak_percent')} | {r('damage_onset_strain_percent')} | "
      f"{r('broken_fraction_at_peak_percent')} | | | one | > 1 (sinusoidal) | "
      f"{r('breaks_shear')} | ~1600 | | | 5 | | | |")
PY
