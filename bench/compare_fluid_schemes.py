#!/usr/bin/env python3
"""The checks of bench/fluid_scheme_guard.sh: implicit against explicit, 1 against 2 threads.

    bench/compare_fluid_schemes.py OUT_DIR CASE:SEEDS...   (e.g. rate1.0_sat1.0:1,2,3)

Reads OUT_DIR/CASE_seedS_{explicit,implicit,implicit_t2[,explicit_half]}.{json,h5} (curves through
h5dump, from Debian's hdf5-tools). Prints one Markdown table and exits 1 when a check fails.
"""
import bisect
import json
import os
import re
import subprocess
import sys

F_T_TOLERANCE = 0.005         # relative
PRESSURE_TOLERANCE = 0.01     # of the explicit run's mean-pressure range
DRIFT_TOLERANCE = 1e-12       # relative water mass drift
WALL_KEYS = re.compile(r"^wall_|_s_wall$")


def summary(path):
    text = open(path).read()
    return json.loads(text[text.find("{"):text.rfind("}") + 1])


def dataset(path, name):
    out = subprocess.run(["h5dump", "-d", name, "-y", "-w0", "-m", "%.17g", path],
                         capture_output=True, text=True, check=True).stdout
    start = out.find("DATA {") + len("DATA {")
    body = out[start:out.find("}", start)]
    return [float(v) for v in re.findall(r"[-+]?(?:[0-9]*\.)?[0-9]+(?:[eE][-+]?[0-9]+)?|nan|inf", body)]


def interpolate(xs, ys, x):
    i = bisect.bisect_left(xs, x)
    if i <= 0:
        return ys[0]
    if i >= len(xs):
        return ys[-1]
    t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]) if xs[i] > xs[i - 1] else 0.0
    return ys[i - 1] + t * (ys[i] - ys[i - 1])


def pressure_differences(reference, other, peak_strain):
    """Largest |mean-pressure difference| / range before (and at) the peak and after it."""
    sr, pr = dataset(reference, "/curve/strain"), dataset(reference, "/curve/mean_pressure")
    so, po = dataset(other, "/curve/strain"), dataset(other, "/curve/mean_pressure")
    span = (max(pr) - min(pr)) or 1.0
    before = after = 0.0
    for s, p in zip(sr, pr):
        d = abs(interpolate(so, po, s) - p) / span
        if s <= peak_strain:
            before = max(before, d)
        else:
            after = max(after, d)
    return before, after


def curves_identical(a, b):
    names = ["strain", "stress", "mean_pressure", "liquid_mass", "gas_mass"]
    return all(dataset(a, "/curve/" + n) == dataset(b, "/curve/" + n) for n in names)


def main():
    out, cases = sys.argv[1], sys.argv[2:]
    failed = []
    print("| case | seed | f_t explicit / implicit [MPa] | diff | f_t explicit, half step | p diff to peak (of range) | after peak: implicit / explicit half step | water drift explicit / implicit | 1 = 2 threads | wall explicit / implicit [s] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    mark = lambda ok: "" if ok else " **FAIL**"
    for spec in cases:
        case, seeds = spec.split(":")
        ft_sums = [0.0, 0.0]
        for seed in seeds.split(","):
            base = f"{out}/{case}_seed{seed}"
            f = {k: f"{base}_{k}" for k in ("explicit", "explicit_half", "implicit", "implicit_t2")}
            s = {k: summary(v + ".json") for k, v in f.items() if os.path.exists(v + ".json")}
            ft_e, ft_i = s["explicit"]["tensile_strength_mpa"], s["implicit"]["tensile_strength_mpa"]
            ft_sums[0] += ft_e
            ft_sums[1] += ft_i
            peak = s["explicit"]["strain_at_peak_percent"] / 100.0
            before, after = pressure_differences(f["explicit"] + ".h5", f["implicit"] + ".h5", peak)
            half = "explicit_half" in s
            before_half, after_half = pressure_differences(f["explicit"] + ".h5", f["explicit_half"] + ".h5", peak) if half else (0.0, None)
            # Just before the peak the first cracks make the pressure sensitive to any change:
            # the bound is 1 % or the explicit scheme's own change at half its step, if larger.
            pressure_bound = max(PRESSURE_TOLERANCE, before_half)
            drift_e, drift_i = s["explicit"]["water_mass_drift_rel"], s["implicit"]["water_mass_drift_rel"]
            strip = lambda d: {k: v for k, v in d.items() if not WALL_KEYS.search(k)}
            threads_same = strip(s["implicit"]) == strip(s["implicit_t2"]) and \
                curves_identical(f["implicit"] + ".h5", f["implicit_t2"] + ".h5")
            checks = {
                "pressure": before <= pressure_bound,
                "drift": abs(drift_e) <= DRIFT_TOLERANCE and abs(drift_i) <= DRIFT_TOLERANCE,
                "threads": threads_same,
            }
            failed += [f"{case} seed {seed}: {k}" for k, ok in checks.items() if not ok]
            half_ft = f"{s['explicit_half']['tensile_strength_mpa']:.4f}" if half else "-"
            half_after = f"{100 * after_half:.1f} %" if half else "-"
            half_before = f" (explicit half step: {100 * before_half:.2f} %)" if half else ""
            print(f"| {case} | {seed} | {ft_e:.4f} / {ft_i:.4f} | {100 * (ft_i - ft_e) / ft_e:+.2f} % | {half_ft} | "
                   f"{100 * before:.2f} %{half_before}{mark(checks['pressure'])} | {100 * after:.1f} % / {half_after} | "
                  f"{drift_e:.1e} / {drift_i:.1e}{mark(checks['drift'])} | "
                  f"{'yes' if threads_same else 'no **FAIL**'} | {s['explicit']['wall_s']:.1f} / {s['implicit']['wall_s']:.1f} |")
        diff = (ft_sums[1] - ft_sums[0]) / ft_sums[0]
        ok = abs(diff) <= F_T_TOLERANCE
        if not ok:
            failed.append(f"{case}: mean f_t")
        n = len(seeds.split(","))
        print(f"| {case} | mean of {n} | {ft_sums[0] / n:.4f} / {ft_sums[1] / n:.4f} | {100 * diff:+.2f} %{mark(ok)} | | | | | | |")
    print()
    print("targets: mean f_t over the seeds within 0.5 %; mean pressure within 1 % of its range up to "
          "the peak (or within the explicit run's own change at half its step, where larger); water "
          "drift within 1e-12; 1 and 2 threads identical")
    if failed:
        print("FAILED: " + ", ".join(failed))
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
