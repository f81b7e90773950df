#!/usr/bin/env python3
"""Table of bench/performance.sh: every figure beside its target; exit 1 if one is missed.

    bench/performance_report.py RESULTS.jsonl
"""
import json
import statistics
import sys


def main():
    rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    dem = [r for r in rows if r["figure"] == "dem_steps"]
    runs = {r["name"]: r for r in rows if r["figure"] == "coupled_run"}
    table, missed = [], []

    def figure(what, value, target, ok, note=""):
        table.append((what, value, target, "met" if ok else "MISSED", note))
        if ok is False:
            missed.append(what)

    def stated(what, value, note=""):
        table.append((what, value, "(stated)", "", note))

    small = [r for r in dem if r["threads"] == 1 and r["particles"] < 5000]
    if small:
        us = small[0]["us_per_step"]
        figure(f"dry DEM step, {small[0]['particles']} particles, 1 thread", f"{us:.1f} us", "<= 45 us", us <= 45,
               f"{small[0]['ns_per_particle_step']:.1f} ns/particle-step")
    big = {r["threads"]: r for r in dem if r["particles"] > 10000}
    if 1 in big and 2 in big:
        ratio = big[1]["us_per_step"] / big[2]["us_per_step"]
        figure(f"DEM steps, {big[1]['particles']} particles, 1 / 2 threads", f"{ratio:.2f}x", ">= 1.8x", ratio >= 1.8,
               f"{big[1]['us_per_step']:.0f} / {big[2]['us_per_step']:.0f} us")
    dynamic = [r for n, r in runs.items() if n.startswith("dynamic_t2_")]
    dry_dynamic = [r for n, r in runs.items() if n.startswith("dry_dynamic_t2_")]
    if dynamic:
        wall = statistics.median(r["wall_s"] for r in dynamic)
        r = dynamic[0]
        figure("dynamic coupled run, 2 threads (median)", f"{wall:.2f} s", "<= 1.5 s", wall <= 1.5,
               f"DEM {statistics.median(x['wall_dem_s'] for x in dynamic):.2f} s, fluid "
               f"{statistics.median(x['wall_fluid_s'] for x in dynamic):.2f} s, {r['steps']} steps, "
               f"{r['fluid_steps']} fluid steps, flow_solve_steps {r.get('flow_solve_steps')}, of {len(dynamic)}")
        if dry_dynamic:
            dry = statistics.median(r["wall_s"] for r in dry_dynamic)
            figure("dynamic coupled run over the dry one (medians)", f"{wall / dry:.2f}x", "<= 2x", wall / dry <= 2,
                   f"dry {dry:.2f} s, of {len(dry_dynamic)}")
    for threads in (2, 1):
        r = runs.get(f"quasi_static_t{threads}")
        if not r:
            continue
        note = (f"DEM {r['wall_dem_s']:.1f} s, fluid {r['wall_fluid_s']:.1f} s, remesh {r['wall_remesh_s']:.1f} s, "
                f"{r['steps']} steps, {r['fluid_steps']} fluid steps, stop {r['stop_reason']}")
        note += f", flow_solve_steps {r.get('flow_solve_steps')}"
        if threads == 2:
            figure("quasi-static coupled run, 2 threads", f"{r['wall_s']:.1f} s", "<= 60 s", r["wall_s"] <= 60, note)
            dry = runs.get("dry_quasi_static_t2")
            if dry:
                ratio = r["wall_s"] / dry["wall_s"]
                figure("quasi-static coupled run over the dry one, 2 threads", f"{ratio:.2f}x", "<= 3x", ratio <= 3,
                       f"dry {dry['wall_s']:.1f} s, {dry['steps']} steps")
        else:
            stated("quasi-static coupled run, 1 thread", f"{r['wall_s']:.1f} s", note)
    base = runs.get("scale_50mm")
    if base:
        cost = lambda r: (r["wall_dem_s"] + r["wall_fluid_s"] + r["wall_remesh_s"]) / (r["steps"] * r["particles"])
        stated(f"coupled cost per particle-step, {base['particles']} particles", f"{1e9 * cost(base):.0f} ns",
               f"{base['steps']} steps; {1024 * base['peak_rss_mb'] / base['particles']:.1f} KiB/particle peak RSS")
        for name, r in sorted(runs.items()):
            if not name.startswith("scale_") or r is base:
                continue
            ratio = cost(r) / cost(base)
            figure(f"coupled cost per particle-step, {r['particles']} particles ({r['size_mm']} mm), over the default's",
                   f"{ratio:.2f}x", "<= 1.5x", ratio <= 1.5,
                   f"{1e9 * cost(r):.0f} ns, {r['steps']} steps; memory {1024 * r['peak_rss_mb'] / r['particles']:.1f} "
                   f"KiB/particle (peak RSS {r['peak_rss_mb']:.0f} MB)")
    for r in rows:
        if r["figure"] == "specimen_generation_s":
            stated(f"specimen generation, {r['size_mm']} mm (not in the run times)", f"{r['value']} s")
    print("| figure | ours | target | | notes |")
    print("| --- | --- | --- | --- | --- |")
    for row in table:
        print("| " + " | ".join(str(c) for c in row) + " |")
    if missed:
        print(f"\nMISSED {len(missed)} target(s): " + "; ".join(missed))
        sys.exit(1)
    print("\nall targets met")


if __name__ == "__main__":
    main()
