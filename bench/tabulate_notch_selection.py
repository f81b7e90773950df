#!/usr/bin/env python3
"""Tables of the default-notch selection (bench/notch_selection.sh), beside the paper's
figures (docs/paper_reference.json). Markdown on stdout, for docs/VALIDATION.md.

Usage: bench/tabulate_notch_selection.py [OUT_DIR]   (default bench/results/notch_selection)
"""
import json
import pathlib
import re
import statistics
import sys

root = pathlib.Path(__file__).resolve().parent.parent
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else root / "bench/results/notch_selection")
paper = json.loads((root / "docs/paper_reference.json").read_text())["dry"]

runs = {}  # (n, height, rate) -> [summary]
for f in sorted(out.glob("notch*_h*_seed*_rate*.json")):
    m = re.match(r"notch(\d+)_h([\d.]+)_seed(\d+)_rate([\d.]+)\.json", f.name)
    runs.setdefault((int(m[1]), m[2], m[4]), []).append(json.loads(f.read_text()))


def ms(values, fmt):
    if not values:
        return "-"
    if len(values) == 1:
        return format(values[0], fmt)
    return f"{format(statistics.mean(values), fmt)} ± {format(statistics.stdev(values), fmt)}"


def ref(key):
    r = paper[key]
    return f"{r['min']}-{r['max']}" if "min" in r else str(r["value"])


columns = [
    ("single macro-crack", None),
    ("f_t MPa", lambda j: j["tensile_strength_mpa"], ".2f", "tensile_strength_mpa"),
    ("E (gauge) GPa", lambda j: j["elastic_modulus_gpa"], ".1f", "elastic_modulus_gpa"),
    ("E (boundary) GPa", lambda j: j["elastic_modulus_boundary_gpa"], ".1f", None),
    ("damage onset %", lambda j: j["damage_onset_strain_percent"], ".4f", "damage_onset_strain_percent"),
    ("strain at peak %", lambda j: j["strain_at_peak_percent"], ".4f", "strain_at_peak_percent"),
    ("broken at peak %", lambda j: 100 * j["broken_fraction_at_peak"], ".2f", "broken_fraction_at_peak_percent"),
    ("full-strength broken at peak %", lambda j: 100 * j["broken_fraction_at_peak_strong"], ".2f", None),
    ("macro-crack share %", lambda j: 100 * j["macro_crack_share"], ".0f", None),
    ("height range mm", lambda j: j["macro_crack_height_range_mm"], ".1f", None),
    ("tortuosity", lambda j: j["macro_crack_tortuosity"], ".3f", None),
]
for rate in ("0.01", "1.0"):
    print(f"\n**Strain rate {rate} 1/s** (seeds 301-305, stress-free start)\n")
    print("| notch | " + " | ".join(c[0] for c in columns) + " | runs |")
    print("|" + " --- |" * (len(columns) + 2))
    for (n, height, r), js in sorted(runs.items()):
        if r != rate:
            continue
        cells = [f"{sum(bool(j['single_macro_crack']) for j in js)}/{len(js)}"]
        cells += [ms([c[1](j) for j in js], c[2]) for c in columns[1:]]
        shape = "one row" if height == "1.4" else "two rows"
        print(f"| {n} per notch, {shape} ({height} mm) | " + " | ".join(cells) + f" | {len(js)} |")
    cells = ["one" if paper["single_macro_crack"]["value"] else "-"]
    cells += [ref(c[3]) if c[3] else "-" for c in columns[1:]]
    print("| paper | " + " | ".join(cells) + " | |")
sel = out / "selected.txt"
if sel.exists():
    n, height = sel.read_text().split(":")
    print(f"\nselected: notch_particles {n}, notch_height_mm {height.strip()}")
