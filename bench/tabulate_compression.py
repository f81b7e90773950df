#!/usr/bin/env python3
"""Tables of bench/compression.sh (issue 22): the dry compression/tension pairs and the wet
compression cases found in OUT_DIR, as Markdown, figures exactly as the summaries hold them.
Usage: bench/tabulate_compression.py OUT_DIR"""
import json
import pathlib
import re
import statistics
import sys

out = pathlib.Path(sys.argv[1])


def load(name):
    p = out / f"{name}.json"
    return json.loads(p.read_text()) if p.exists() and p.stat().st_size else None


def ms(values, digits):
    values = [v for v in values if v is not None]
    if not values:
        return "–"
    if len(values) == 1:
        return f"{values[0]:.{digits}f}"
    return f"{statistics.mean(values):.{digits}f} ± {statistics.stdev(values):.{digits}f}"


cases = sorted({m.groups() for p in out.glob("dry_compression_seed*_rate*.json")
                for m in [re.match(r"dry_compression_seed(\d+)_rate([0-9.]+)\.json", p.name)] if m},
               key=lambda t: (float(t[1]), int(t[0])))
if cases:
    print("Dry, per seed:\n")
    head = ("rate 1/s", "seed", "f_c MPa", "f_t MPa", "f_c / f_t", "E_c GPa", "E_t GPa", "eps_peak,c %",
            "nu", "zero dilatancy eps %", "sigma / f_c there", "broken@peak %", "crack pattern",
            "macro incl. deg", "elong.", "plane incl. deg", "breaks t/s", "stop", "wall s")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    by_rate = {}
    for seed, rate in cases:
        c = load(f"dry_compression_seed{seed}_rate{rate}")
        t = load(f"dry_tension_seed{seed}_rate{rate}")
        if c is None:
            continue
        fc = c["compressive_strength_mpa"]
        ft = t["tensile_strength_mpa"] if t else None
        by_rate.setdefault(rate, []).append((c, t))
        print("| " + " | ".join([
            rate, seed, f"{fc:.2f}", f"{ft:.3f}" if ft else "–", f"{fc / ft:.2f}" if ft else "–",
            f"{c['elastic_modulus_gpa']:.2f}", f"{t['elastic_modulus_gpa']:.2f}" if t else "–",
            f"{c['strain_at_peak_percent']:.4f}", f"{c['poisson_ratio']:.3f}",
            f"{c['zero_dilatancy_strain_percent']:.4f}", f"{c['zero_dilatancy_stress_ratio']:.2f}",
            f"{100 * c['broken_fraction_at_peak']:.2f}", c["crack_pattern"],
            f"{c['macro_crack_inclination_deg']:.1f}", f"{c['macro_crack_elongation']:.2f}",
            f"{c['crack_plane_mean_inclination_deg']:.1f}", f"{c['breaks_tension']}/{c['breaks_shear']}",
            c["stop_reason"], f"{c['wall_s']:.0f}"]) + " |")
    print("\nDry, mean ± sd over the seeds:\n")
    head = ("rate 1/s", "n", "f_c MPa", "f_t MPa", "f_c / f_t", "E_c GPa", "E_t GPa", "E_c / E_t", "nu",
            "eps_peak,c %", "zero dilatancy sigma / f_c")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for rate, pairs in sorted(by_rate.items(), key=lambda kv: float(kv[0])):
        full = [(c, t) for c, t in pairs if t]
        print("| " + " | ".join([
            rate, str(len(pairs)), ms([c["compressive_strength_mpa"] for c, _ in pairs], 2),
            ms([t["tensile_strength_mpa"] for _, t in full], 3),
            ms([c["compressive_strength_mpa"] / t["tensile_strength_mpa"] for c, t in full], 2),
            ms([c["elastic_modulus_gpa"] for c, _ in pairs], 2), ms([t["elastic_modulus_gpa"] for _, t in full], 2),
            ms([c["elastic_modulus_gpa"] / t["elastic_modulus_gpa"] for c, t in full], 3),
            ms([c["poisson_ratio"] for c, _ in pairs], 3), ms([c["strain_at_peak_percent"] for c, _ in pairs], 4),
            ms([c["zero_dilatancy_stress_ratio"] for c, _ in pairs], 2)]) + " |")

wet = sorted(out.glob("wet_*.json"))
if wet:
    print("\nWet (compression, sealed), per case:\n")
    head = ("case", "f_c MPa", "f_c / dry", "E GPa", "mean p max MPa", "max p max MPa", "mean p at peak MPa",
            "cavitated max %", "water drift", "remeshes", "wall s")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for p in wet:
        j = json.loads(p.read_text())
        m = re.match(r"wet_(.+)_seed(\d+)_rate([0-9.]+)\.json", p.name)
        dry = load(f"dry_compression_seed{m.group(2)}_rate{m.group(3)}") if m else None
        ratio = f"{j['compressive_strength_mpa'] / dry['compressive_strength_mpa']:.3f}" if dry else "–"
        print("| " + " | ".join([
            p.stem, f"{j['compressive_strength_mpa']:.2f}", ratio, f"{j['elastic_modulus_gpa']:.2f}",
            f"{j['mean_pressure_max_mpa']:.3f}", f"{j.get('max_pore_pressure_max_mpa', 0):.3f}",
            f"{j.get('mean_pore_pressure_at_peak_mpa', 0):.3f}", f"{100 * j['cavitated_fraction_max']:.2f}",
            f"{j['water_mass_drift_rel']:.1e}", str(j["remeshes"]), f"{j['wall_s']:.0f}"]) + " |")

if wet:
    print("\nWet against dry, mean ± sd over the seeds (f_c / f_c of the same seed dry):\n")
    head = ("case", "rate 1/s", "n", "f_c MPa", "f_c / dry", "E GPa", "mean p max MPa", "mean p at peak MPa",
            "cavitated max %", "max abs water drift")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    groups = {}
    for p in wet:
        m = re.match(r"wet_(.+)_seed(\d+)_rate([0-9.]+)\.json", p.name)
        if m:
            groups.setdefault((m.group(1), m.group(3)), []).append((json.loads(p.read_text()), load(f"dry_compression_seed{m.group(2)}_rate{m.group(3)}")))
    for (case, rate), rows in sorted(groups.items()):
        print("| " + " | ".join([
            case, rate, str(len(rows)), ms([j["compressive_strength_mpa"] for j, _ in rows], 2),
            ms([j["compressive_strength_mpa"] / d["compressive_strength_mpa"] for j, d in rows if d], 3),
            ms([j["elastic_modulus_gpa"] for j, _ in rows], 2), ms([j["mean_pressure_max_mpa"] for j, _ in rows], 3),
            ms([j.get("mean_pore_pressure_at_peak_mpa", 0) for j, _ in rows], 3),
            ms([100 * j["cavitated_fraction_max"] for j, _ in rows], 2),
            f"{max(abs(j['water_mass_drift_rel']) for j, _ in rows):.1e}"]) + " |")

sens = sorted(out.glob("sens_*_compression.json"))
if sens:
    print("\nWhat sets f_c / f_t (seed 1, 1.0 1/s, one contact parameter changed):\n")
    head = ("change", "f_c MPa", "f_t MPa", "f_c / f_t", "breaks t/s (compression)", "crack pattern")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    base_c, base_t = load("dry_compression_seed1_rate1.0"), load("dry_tension_seed1_rate1.0")
    rows = [("none (defaults)", base_c, base_t)] if base_c and base_t else []
    for p in sens:
        name = p.stem[len("sens_"):-len("_compression")]
        rows.append((name, json.loads(p.read_text()), load(f"sens_{name}_tension")))
    for name, c, t in rows:
        fc, ft = c["compressive_strength_mpa"], t["tensile_strength_mpa"] if t else None
        print("| " + " | ".join([name, f"{fc:.2f}", f"{ft:.3f}" if ft else "–", f"{fc / ft:.2f}" if ft else "–",
                                 f"{c['breaks_tension']}/{c['breaks_shear']}", c["crack_pattern"]]) + " |")
