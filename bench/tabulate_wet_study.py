#!/usr/bin/env python3
"""Tabulates bench/wet_study.sh results beside the paper's figures (model-notes section 4).

Usage: tabulate_wet_study.py OUT_DIR   -> prints Markdown tables on stdout, one set per
outer boundary (sealed, drained). Wet-vs-dry changes are computed per seed on the same
specimen, then averaged over seeds.
"""
import glob
import json
import os
import re
import statistics
import sys

# The paper's figures (the paper's Figs. 9-18, section 5; model-notes section 4), from the one
# data file docs/paper_reference.json, as its `text` prints them.
_REF = json.loads(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                                    "paper_reference.json")).read())
_WET = _REF["wet_vs_dry_saturated"]
PAPER = {
    (rate, key): _WET[name]["text"][rate]
    for rate in ("0.01", "1.0")
    for key, name in (("ft_change_pct", "tensile_strength_change_percent"),
                      ("strain_change_pct", "strain_at_peak_change_percent"),
                      ("visc_change_pct", "halved_viscosity_strength_change_percent"),
                      ("p_mean", "mean_pore_pressure_mpa"),
                      ("v_mean_max", "mean_fluid_speed_max_m_s"),
                      ("v_peak", "max_fluid_speed_at_peak_m_s"))
}
PAPER_PMAX = dict(_REF["partly_saturated"]["mean_pore_pressure_peak_mpa"]["text"])


def load(out, boundary):
    """Runs of one boundary, keyed (seed, rate, sat, mu); the dry runs serve every boundary."""
    runs = {}
    for path in glob.glob(os.path.join(out, "*.json")):
        m = re.match(r"seed(\d+)_rate([\d.]+)_sat([\d.]+)_mu([\d.e-]+)_(\w+)\.json",
                     os.path.basename(path))
        if not m:
            continue
        seed, rate, sat, mu, b = m.groups()
        if b != boundary and sat != "0":
            continue
        with open(path) as f:
            runs[(seed, rate, sat, mu)] = json.load(f)
    return runs


def boundaries(out):
    found = set()
    for path in glob.glob(os.path.join(out, "*.json")):
        m = re.match(r".*_sat(?!0_)[\d.]+_mu[\d.e-]+_(\w+)\.json", os.path.basename(path))
        if m:
            found.add(m.group(1))
    return sorted(found, key=lambda b: (b != "sealed", b))


def fmt(values, digits=3):
    values = [v for v in values if v is not None]
    if not values:
        return "n/a"
    mean = statistics.mean(values)
    if len(values) == 1:
        return f"{mean:.{digits}g}"
    return f"{mean:.{digits}g} ± {statistics.stdev(values):.2g}"


def main():
    out = sys.argv[1]
    for boundary in boundaries(out):
        print(f"## Boundary: {boundary}\n")
        table(load(out, boundary))


def table(runs):
    seeds = sorted({k[0] for k in runs}, key=int)
    rates = sorted({k[1] for k in runs}, key=float)
    sats = ["0", "0.3", "0.5", "0.7", "1.0"]
    mu = "10.02e-4"
    print(f"Seeds: {', '.join(seeds)} (mean ± standard deviation over seeds)\n")
    for rate in rates:
        print(f"### Strain rate {rate} 1/s\n")
        print("| alpha_q | f_t MPa | strain at peak % | mean pore pressure max / min MPa "
              "| mean fluid speed max m/s | max fluid speed at peak m/s | f_t change vs dry "
              "| cavitated fraction max | breaks near mid-height | stopped by |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for sat in sats:
            rs = [runs.get((s, rate, sat, mu)) for s in seeds]
            dry = [runs.get((s, rate, "0", mu)) for s in seeds]
            ft = [r["tensile_strength_mpa"] if r else None for r in rs]
            eps = [r["strain_at_peak_percent"] if r else None for r in rs]
            change = [100 * (r["tensile_strength_mpa"] / d["tensile_strength_mpa"] - 1)
                      for r, d in zip(rs, dry) if r and d]
            if sat == "0":
                pmax = pmin = vmean = vpeak = "dry"
            else:
                pmax = fmt([r["mean_pressure_max_mpa"] if r else None for r in rs], 6)
                pmin = fmt([r["mean_pressure_min_mpa"] if r else None for r in rs], 6)
                vmean = fmt([r["mean_fluid_speed_max_m_s"] if r else None for r in rs])
                vpeak = fmt([r["max_fluid_speed_at_peak_m_s"] if r else None for r in rs])
            ch = "-" if sat == "0" else (fmt(change) + " %")
            cav = "-" if sat == "0" else fmt([r.get("cavitated_fraction_max", 0) if r else None for r in rs], 2)
            mid = fmt([r["breaks_near_mid_height_fraction"] if r else None for r in rs], 2)
            stops = ", ".join(sorted({r["stop_reason"] for r in rs if r})) or "n/a"
            print(f"| {sat} | {fmt(ft)} | {fmt(eps)} | {pmax} / {pmin} | {vmean} | {vpeak} | {ch} "
                  f"| {cav} | {mid} | {stops} |")
        rs_v = [runs.get((s, rate, "1.0", "5.01e-4")) for s in seeds]
        rs_1 = [runs.get((s, rate, "1.0", mu)) for s in seeds]
        vchange = [100 * (v["tensile_strength_mpa"] / w["tensile_strength_mpa"] - 1)
                   for v, w in zip(rs_v, rs_1) if v and w]
        print(f"| 1.0, mu_q halved | {fmt([r['tensile_strength_mpa'] if r else None for r in rs_v])} "
              f"| {fmt([r['strain_at_peak_percent'] if r else None for r in rs_v])} | | | "
              f"| {fmt(vchange)} % vs mu_q = 10.02e-4 | | | |\n")
        sat1 = [runs.get((s, rate, "1.0", mu)) for s in seeds]
        dry = [runs.get((s, rate, "0", mu)) for s in seeds]
        ftc = [100 * (w["tensile_strength_mpa"] / d["tensile_strength_mpa"] - 1) for w, d in zip(sat1, dry) if w and d]
        epc = [100 * (w["strain_at_peak_percent"] / d["strain_at_peak_percent"] - 1) for w, d in zip(sat1, dry) if w and d]
        print("| alpha_q = 1 vs dry, same specimen | ours | paper |")
        print("| --- | --- | --- |")
        print(f"| tensile strength | {fmt(ftc)} % | {PAPER[(rate, 'ft_change_pct')]} |")
        print(f"| strain at peak | {fmt(epc)} % | {PAPER[(rate, 'strain_change_pct')]} |")
        print(f"| viscosity halved: strength | {fmt(vchange)} % | {PAPER[(rate, 'visc_change_pct')]} |")
        print(f"| mean pore pressure max / min | {fmt([w['mean_pressure_max_mpa'] for w in sat1 if w], 6)} / "
              f"{fmt([w['mean_pressure_min_mpa'] for w in sat1 if w], 6)} MPa | {PAPER[(rate, 'p_mean')]} |")
        print(f"| mean pore fluid speed (max) | {fmt([w['mean_fluid_speed_max_m_s'] for w in sat1 if w])} m/s "
              f"| {PAPER[(rate, 'v_mean_max')]} |")
        print(f"| max fluid speed at peak | {fmt([w['max_fluid_speed_at_peak_m_s'] for w in sat1 if w])} m/s "
              f"| {PAPER[(rate, 'v_peak')]} |")
        for sat, text in PAPER_PMAX.items():
            r = [runs.get((s, rate, sat, mu)) for s in seeds]
            print(f"| alpha_q = {sat}: mean pressure max | {fmt([x['mean_pressure_max_mpa'] for x in r if x], 6)} MPa | {text} |")
        print()


if __name__ == "__main__":
    main()
