#!/usr/bin/env bash
# Nearly saturated jobs on many seeds must run to their end (issue: about one saturated job
# in ten used to hang a worker, and saturation 0.99 aborted). Runs the default specimen at
# the dynamic rate for every seed and saturation, and prints one line per run: how it
# ended (stop reason, or the error), f_t, the lowest pore pressure, the largest cavitated
# share of the pore volume and the wall time. Exits non-zero if any run failed.
#   bench/saturated_robustness.sh [BUILD_DIR] [OUT_DIR]
#   env: SEEDS="20 21 ... 29", SATS="0.9 0.95 0.99 1.0", RATE=1.0, JOBS=1,
#        FLUID_SCHEME (default: the solver's default, implicit)
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-build}" "${2:-bench/results/saturated_robustness}"  # relative to the working folder
bench_defaults SEEDS="20 21 22 23 24 25 26 27 28 29" SATS="0.9 0.95 0.99 1.0" RATE=1.0 JOBS=1 \
  FLUID_SCHEME=implicit
porodem="$(cd "$build" && pwd)/porodem"

run_case() {
  local seed=$1 sat=$2 name="seed${1}_sat${2}"
  [[ -s "$out/$name.json" || -s "$out/$name.err" ]] && return 0
  if "$porodem" run --seed "$seed" --saturation "$sat" --strain_rate_per_s "$RATE" --fluid_scheme "$FLUID_SCHEME" \
       --out "$out/$name.h5" --json >"$out/$name.json.part" 2>"$out/$name.log"; then
    mv "$out/$name.json.part" "$out/$name.json"
  else
    tr '\r' '\n' <"$out/$name.log" | grep -v '^strain' | tail -1 >"$out/$name.err"
    rm -f "$out/$name.json.part"
  fi
  rm -f "$out/$name.h5" "$out/$name.xdmf"
}
export -f run_case
export porodem out RATE FLUID_SCHEME
for seed in $SEEDS; do for sat in $SATS; do echo "$seed $sat"; done; done |
  xargs -P "$JOBS" -L 1 bash -c 'run_case $0 $1'

python3 - "$out" <<'PY'
import glob, json, os, re, sys
out = sys.argv[1]
rows, failed = [], 0
for path in glob.glob(os.path.join(out, "seed*_sat*.*")):
    m = re.match(r"seed(\d+)_sat([\d.]+)\.(json|err)$", os.path.basename(path))
    if not m:
        continue
    seed, sat, kind = int(m[1]), m[2], m[3]
    if kind == "json":
        d = json.load(open(path))
        rows.append((seed, sat, d["stop_reason"], f"{d['tensile_strength_mpa']:.3f}",
                     f"{d.get('min_pore_pressure_mpa', float('nan')):.5f}",
                     f"{d.get('cavitated_fraction_max', 0):.4f}", f"{d['wall_s']:.1f}"))
    else:
        failed += 1
        rows.append((seed, sat, "FAILED: " + open(path).read().strip()[:160], "", "", "", ""))
print("| seed | saturation | ended | f_t MPa | min pore pressure MPa | cavitated fraction max | wall s |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for r in sorted(rows):
    print("| " + " | ".join(str(x) for x in r) + " |")
print(f"\n{len(rows)} runs, {failed} failed")
sys.exit(1 if failed else 0)
PY
