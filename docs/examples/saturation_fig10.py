#!/usr/bin/env python3
"""The paper's saturation study through the Python client, plotted as its Fig. 10: the
tensile strength f_t against the initial saturation, one line per strain rate, with the
spread over the seeds as error bars.

    porodem serve &                                    # or ./server/start.sh
    python3 docs/examples/saturation_fig10.py          # paper-study.json: 30 jobs, long
    python3 docs/examples/saturation_fig10.py --study docs/examples/saturation-study.json  # 6 small jobs, ~1 min

Needs the client installed (README: `pip install --no-index --no-build-isolation -e
clients/python` in a venv) or `PYTHONPATH=clients/python`, and matplotlib (Debian:
python3-matplotlib). Results already computed are reused, so a second run is quick.
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")  # files, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import porodem  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--server", default=os.environ.get("PORODEM_SERVER", "http://127.0.0.1:8080"))
    ap.add_argument("--token", default=os.environ.get("PORODEM_TOKEN"))
    ap.add_argument("--study", default=os.path.join(HERE, "paper-study.json"),
                    help="the study file: {base, sweep} (default: the paper's study)")
    ap.add_argument("--out", default="fig10.png", help="the figure (PNG, PDF, SVG by extension)")
    args = ap.parse_args()

    with open(args.study) as f:
        spec = json.load(f)
    client = porodem.Client(args.server, token=args.token)
    study = client.submit_study(base=spec.get("base", {}), sweep=spec["sweep"])
    print(f"study {study.id}: {study.data['job_count']} jobs ({study.data.get('reused', 0)} reused)")
    study.wait()
    if study.status != "succeeded":
        raise SystemExit(f"study {study.id} {study.status}: see porodem status {study.id} --study")

    summary = study.summary()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for series in summary["series"]:
        points = [p for p in series["points"] if p["tensile_strength_mpa"] is not None]
        label = ", ".join(f"{k} = {v}" for k, v in series.items() if k != "points") or "all jobs"
        ax.errorbar([p["saturation"] for p in points], [p["tensile_strength_mpa"] for p in points],
                    yerr=[p["tensile_strength_mpa_std"] for p in points], marker="o", capsize=3,
                    label=label.replace("strain_rate_per_s", "strain rate [1/s]"))
    ax.set_xlabel("initial saturation alpha_q [-]")
    ax.set_ylabel("tensile strength f_t [MPa]")
    ax.set_title("Fig. 10: f_t against saturation (mean and spread over seeds)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print(f"figure -> {args.out}")
    for series in summary["series"]:
        for p in series["points"]:
            print(f"  {series.get('strain_rate_per_s', '-')}  S = {p['saturation']:.2f}  "
                  f"f_t = {p['tensile_strength_mpa']:.3f} +- {p['tensile_strength_mpa_std']:.3f} MPa (n = {p['n']})")


if __name__ == "__main__":
    main()
