#!/usr/bin/env python3
"""Issue 20's guard, "faster must give the same answer": candidate runs against today's.

    bench/compare_guard.py OUT_DIR [CANDIDATE [KEY]]

Reads OUT_DIR/sat{S}_{boundary}_seed{N}_{unscaled,CANDIDATE[,CANDIDATE_t2]}.{json,h5} (curves
through h5dump, from Debian's hdf5-tools) and, where present, the reference at dt/2
(`unscaled_half`, the noise floor). CANDIDATE is `auto` (density_scaling_guard.sh, the
default) or `multirate` (multirate_guard.sh); KEY the summary key printed as the
candidate's setting (density_scaling, flow_solve_steps). Prints Markdown tables and exits 1
when a check fails. The tolerances are issue 20's guard.
"""
import os
import pathlib
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_fluid_schemes import curves_identical, pressure_differences, summary  # noqa: E402

F_T = 0.01          # mean f_t, relative
MODULUS = 0.02      # mean E, relative
PEAK_STRAIN = 0.03  # mean strain at peak, relative
WET_MINUS_DRY = 1.0 # percentage points
MID_SHARE = 0.1     # share of breaks near mid-height, absolute
PRESSURE = 0.02     # of the unscaled run's mean-pressure range, up to the peak
DRIFT = 1e-12

out = pathlib.Path(sys.argv[1])
cand = sys.argv[2] if len(sys.argv) > 2 else "auto"
key = sys.argv[3] if len(sys.argv) > 3 else "density_scaling"
runs = {}
for f in out.glob("sat*_seed*_*.json"):
    m = re.match(r"sat([\d.]+)_([a-z]+)_seed(\d+)_(unscaled_half|unscaled|" + cand + "_t2|" + cand + r")\.json$", f.name)
    if m:
        runs[(m[1], m[2], int(m[3]), m[4])] = summary(f)
failed = []
mark = lambda ok: "" if ok else " **FAIL**"
cases = sorted({(s, b) for s, b, _, k in runs if k == "unscaled"}, key=lambda c: (c[1], float(c[0])))
means = {}
print(f"| alpha_q | boundary | seed | {key} | f_t unscaled / {cand} [MPa] | f_t unscaled at dt/2 | E [GPa] | strain at peak [%] | breaks mid | p diff to peak (of range) | water drift {cand} | steps unscaled / {cand} | wall unscaled / {cand} [s] |")
print("|" + " --- |" * 13)
for sat, boundary in cases:
    seeds = sorted(n for s, b, n, k in runs if (s, b, k) == (sat, boundary, "unscaled") and (s, b, n, cand) in runs)
    if not seeds:  # references kept from another guard's run, without candidates here
        continue
    acc = {k: [] for k in ("ft_u", "ft_a", "e_u", "e_a", "p_u", "p_a", "ft_h", "p_h")}
    for n in seeds:
        u, a = runs[(sat, boundary, n, "unscaled")], runs[(sat, boundary, n, cand)]
        h = runs.get((sat, boundary, n, "unscaled_half"))
        # The noise floor: the reference against itself at dt/2 (missing: the reference).
        acc["ft_h"].append((h or u)["tensile_strength_mpa"])
        acc["p_h"].append((h or u)["strain_at_peak_percent"])
        mid_floor = abs(u["breaks_near_mid_height_fraction"] - h["breaks_near_mid_height_fraction"]) if h else 0.0
        acc["ft_u"].append(u["tensile_strength_mpa"]); acc["ft_a"].append(a["tensile_strength_mpa"])
        acc["e_u"].append(u["elastic_modulus_gpa"]); acc["e_a"].append(a["elastic_modulus_gpa"])
        acc["p_u"].append(u["strain_at_peak_percent"]); acc["p_a"].append(a["strain_at_peak_percent"])
        mid_ok = abs(u["breaks_near_mid_height_fraction"] - a["breaks_near_mid_height_fraction"]) <= max(MID_SHARE, mid_floor)
        if not mid_ok:
            failed.append(f"breaks near mid-height, alpha_q {sat} {boundary} seed {n}")
        pcell = "-"
        drift = a.get("water_mass_drift_rel", 0.0)
        if float(sat) > 0:
            ref = str(out / f"sat{sat}_{boundary}_seed{n}_unscaled.h5")
            before, _ = pressure_differences(ref, str(out / f"sat{sat}_{boundary}_seed{n}_{cand}.h5"),
                                             u["strain_at_peak_percent"] / 100)
            floor = 0.0
            if h:
                floor, _ = pressure_differences(ref, str(out / f"sat{sat}_{boundary}_seed{n}_unscaled_half.h5"),
                                                u["strain_at_peak_percent"] / 100)
            p_ok = before <= max(PRESSURE, floor)
            pcell = f"{100 * before:.2f} %" + (f" (dt/2: {100 * floor:.2f} %)" if h else "") + mark(p_ok)
            if not p_ok:
                failed.append(f"mean pressure, alpha_q {sat} {boundary} seed {n}")
            # A drained boundary exchanges water with its reservoir: conservation is a
            # sealed run's check.
            if abs(drift) >= DRIFT and boundary == "sealed":
                failed.append(f"water drift, alpha_q {sat} {boundary} seed {n}")
        half = f"{h['tensile_strength_mpa']:.4f}" if h else "-"
        print(f"| {sat} | {boundary} | {n} | {a.get(key, '-')} | {u['tensile_strength_mpa']:.4f} / {a['tensile_strength_mpa']:.4f} | {half} | "
              f"{u['elastic_modulus_gpa']:.2f} / {a['elastic_modulus_gpa']:.2f} | "
              f"{u['strain_at_peak_percent']:.4f} / {a['strain_at_peak_percent']:.4f} | "
              f"{u['breaks_near_mid_height_fraction']:.2f} / {a['breaks_near_mid_height_fraction']:.2f}{mark(mid_ok)} | {pcell} | "
              f"{drift:.1e}{mark(abs(drift) < DRIFT or boundary != 'sealed')} | {u['steps']} / {a['steps']} | {u['wall_s']:.1f} / {a['wall_s']:.1f} |")
    means[(sat, boundary)] = {k: statistics.mean(v) for k, v in acc.items()}

print(f"\n| alpha_q | boundary | mean f_t unscaled / {cand} | diff | mean E diff | mean strain at peak diff | wet - dry unscaled / {cand} [points] |")
print("|" + " --- |" * 7)
for (sat, boundary), m in means.items():
    d_ft = m["ft_a"] / m["ft_u"] - 1
    d_e = m["e_a"] / m["e_u"] - 1
    d_p = m["p_a"] / m["p_u"] - 1
    floor_ft = abs(m["ft_h"] / m["ft_u"] - 1)
    floor_p = abs(m["p_h"] / m["p_u"] - 1)
    for name, d, tol in (("f_t", d_ft, max(F_T, floor_ft)), ("E", d_e, MODULUS),
                         ("strain at peak", d_p, max(PEAK_STRAIN, floor_p))):
        if abs(d) > tol:
            failed.append(f"mean {name}, alpha_q {sat} {boundary}: {100 * d:+.2f} %")
    wet = "-"
    dry = means.get(("0", boundary)) or next((v for (s, _), v in means.items() if s == "0"), None)
    if float(sat) > 0 and dry:
        wu = 100 * (m["ft_u"] / dry["ft_u"] - 1)
        wa = 100 * (m["ft_a"] / dry["ft_a"] - 1)
        ok = abs(wa - wu) <= WET_MINUS_DRY
        if not ok:
            failed.append(f"wet minus dry, alpha_q {sat} {boundary}")
        wet = f"{wu:+.2f} / {wa:+.2f}{mark(ok)}"
    print(f"| {sat} | {boundary} | {m['ft_u']:.4f} / {m['ft_a']:.4f} | {100 * d_ft:+.2f} % (dt/2: {100 * floor_ft:.2f} %){mark(abs(d_ft) <= max(F_T, floor_ft))} | "
          f"{100 * d_e:+.2f} %{mark(abs(d_e) <= MODULUS)} | {100 * d_p:+.2f} %{mark(abs(d_p) <= max(PEAK_STRAIN, floor_p))} | {wet} |")

threaded = [k for k in runs if k[3] == cand + "_t2"]
for sat, boundary, n, _ in threaded:
    a = str(out / f"sat{sat}_{boundary}_seed{n}_{cand}.h5")
    b = str(out / f"sat{sat}_{boundary}_seed{n}_{cand}_t2.h5")
    same = curves_identical(a, b) and runs[(sat, boundary, n, cand)]["tensile_strength_mpa"] == runs[(sat, boundary, n, cand + "_t2")]["tensile_strength_mpa"]
    print(f"\n1 and 2 threads, alpha_q {sat} {boundary} seed {n}: {'bit-identical' if same else 'DIFFER **FAIL**'}")
    if not same:
        failed.append("threads")
if not threaded:
    print("\n1 and 2 threads: not run")
print("\nguard: " + ("passed" if not failed else "FAILED: " + "; ".join(failed)))
sys.exit(1 if failed else 0)
