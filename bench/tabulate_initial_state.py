#!/usr/bin/env python3
"""Tables of the initial-state study (bench/initial_state_study.sh) beside the paper.

Usage: bench/tabulate_initial_state.py OUT_DIR [--calibrate TARGET_MPA]

Prints markdown: per strain rate, the mean +- sd over the seeds of every figure against the
bonding stress, then the notch series, then the permeability. --calibrate interpolates the
bonding stress at which the mean quasi-static f_t equals TARGET_MPA (linear between the two
bracketing stresses), the study's one calibrated figure (docs/MODEL.md "Initial state").
A macro-crack counts as single when at least MID_SHARE of the full-strength breaks lie
within 0.1 H0 of mid-height.
"""
import json
import pathlib
import re
import statistics
import sys

MID_SHARE = 0.6
PAPER = {"f_t": "2.70", "E": "16", "onset": "0.013", "peak": "0.018-0.022", "broken": "0.6",
         "crack": "one macro-crack", "kappa": "4.0e-16"}


def load(out):
    runs = {}
    for f in out.glob("*.json"):
        m = re.match(r"(tension|notch(\d+)|perm)_s([0-9.]+)_seed(\d+)_(rate|notch)([0-9.]+)$", f.stem)
        if not m:
            continue
        kind = "tension" if m.group(1) == "tension" else ("perm" if m.group(1) == "perm" else "notch")
        key = (kind, int(m.group(2) or 0), float(m.group(3)), int(m.group(4)), m.group(6))
        try:
            runs[key] = json.loads(f.read_text())
        except json.JSONDecodeError:
            pass
    return runs


def ms(values, fmt):
    if not values:
        return "-"
    if len(values) == 1:
        return fmt.format(values[0])
    return (fmt + " ± " + fmt).format(statistics.mean(values), statistics.stdev(values))


def tension_rows(sel):
    """sel: list of summaries of one configuration."""
    g = lambda k, scale=1.0: [j[k] * scale for j in sel if k in j]
    single = sum(1 for j in sel if j.get("breaks_near_mid_height_fraction", 0) >= MID_SHARE)
    return [
        ms(g("tensile_strength_mpa"), "{:.2f}"),
        ms(g("elastic_modulus_gpa"), "{:.1f}"),
        ms(g("damage_onset_strain_percent"), "{:.4f}"),
        ms(g("strain_at_peak_percent"), "{:.4f}"),
        ms(g("broken_fraction_at_peak", 100), "{:.2f}"),
        ms(g("breaks_near_mid_height_fraction", 100), "{:.0f}"),
        f"{single}/{len(sel)}",
    ]


HEAD = ["f_t MPa", "E GPa", "damage onset %", "strain at peak %", "broken at peak %",
        "breaks near mid-height %", "single macro-crack"]
PAPER_ROW = [PAPER["f_t"], PAPER["E"], PAPER["onset"], PAPER["peak"], PAPER["broken"], "-",
             PAPER["crack"]]


def table(head, rows):
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print()


def main():
    out = pathlib.Path(sys.argv[1])
    runs = load(out)
    rates = sorted({k[4] for k in runs if k[0] != "perm"}, key=float)
    stresses = sorted({k[2] for k in runs if k[0] == "tension"})
    seeds = sorted({k[3] for k in runs})
    print(f"Seeds {', '.join(map(str, seeds))}; mean ± sd over the seeds that finished "
          f"(count in the last column).\n")
    for rate in rates:
        print(f"**Strain rate {rate} 1/s, against the bonding stress** (notch 2.5 mm x 1.4 mm)\n")
        rows = []
        for s in stresses:
            sel = [v for k, v in sorted(runs.items()) if k[0] == "tension" and k[2] == s and k[4] == rate]
            if not sel:
                continue
            init = [j.get("initial_mean_compressive_contact_stress_mpa", 0) for j in sel]
            tens = [100 * j.get("initial_bonds_in_tension_fraction", 0) for j in sel]
            label = "0 (stress_free)" if s == 0 else f"{s:g}"
            rows.append([label] + tension_rows(sel) +
                        [ms(init, "{:.2f}"), ms(tens, "{:.0f}"), str(len(sel))])
        rows.append(["paper"] + PAPER_ROW + ["-", "-", ""])
        table(["bonding stress MPa"] + HEAD + ["residual compressive Fn/Rs² MPa",
                                              "bonds in tension %", "runs"], rows)
    notch_sets = sorted({(k[1], k[2]) for k in runs if k[0] == "notch"})
    if notch_sets:
        for rate in rates:
            print(f"**Strain rate {rate} 1/s, against the notch size**\n")
            rows = []
            for n, s in notch_sets:
                sel = [v for k, v in sorted(runs.items())
                       if k[0] == "notch" and k[1] == n and k[2] == s and k[4] == rate]
                if not sel:
                    continue
                held = [j.get("notch_particles_left", 0) + j.get("notch_particles_right", 0) for j in sel]
                rows.append([f"{n} per notch", f"{s:g}"] + tension_rows(sel) + [str(len(sel))])
            base = [v for k, v in sorted(runs.items())
                    if k[0] == "tension" and k[2] == (notch_sets[0][1]) and k[4] == rate]
            if base:
                nl = [j.get("notch_particles_left", 0) for j in base]
                nr = [j.get("notch_particles_right", 0) for j in base]
                rows.insert(0, [f"2.5 mm deep ({min(nl + nr)}-{max(nl + nr)} per notch)",
                                f"{notch_sets[0][1]:g}"] + tension_rows(base) + [str(len(base))])
            table(["notch", "bonding stress MPa"] + HEAD + ["runs"], rows)
    print("**Permeability of the 10 x 10 mm specimen against the bonding stress** "
          f"(paper {PAPER['kappa']} m²)\n")
    rows = []
    for s in sorted({k[2] for k in runs if k[0] == "perm"}):
        cells = []
        for notch in ("0", "2.5"):
            sel = [v for k, v in sorted(runs.items()) if k[0] == "perm" and k[2] == s and k[4] == notch]
            vals = [j["permeability_m2"] for j in sel if j.get("converged")]
            cells.append(ms(vals, "{:.2e}") if vals else "-")
            if notch == "0":
                ratio = statistics.mean(vals) / 4.0e-16 if vals else float("nan")
        rows.append(["0 (stress_free)" if s == 0 else f"{s:g}"] + cells + [f"{ratio:.1f}"])
    table(["bonding stress MPa", "κ m², no notch", "κ m², notches 2.5 mm", "ratio to paper (no notch)"], rows)

    if "--calibrate" in sys.argv:
        target = float(sys.argv[sys.argv.index("--calibrate") + 1])
        qs = min(rates, key=float)
        pts = []
        for s in stresses:
            sel = [v["tensile_strength_mpa"] for k, v in runs.items()
                   if k[0] == "tension" and k[2] == s and k[4] == qs]
            if len(sel) == len(seeds):
                pts.append((s, statistics.mean(sel)))
        for (s0, f0), (s1, f1) in zip(pts, pts[1:]):
            if (f0 - target) * (f1 - target) <= 0 and f0 != f1:
                s = s0 + (target - f0) * (s1 - s0) / (f1 - f0)
                print(f"calibrated: mean quasi-static f_t = {target} MPa at bonding stress "
                      f"{s:.2f} MPa (between {s0:g} MPa: {f0:.3f} and {s1:g} MPa: {f1:.3f})")
                break
        else:
            print(f"calibrated: {target} MPa not bracketed by {pts}")


if __name__ == "__main__":
    main()
