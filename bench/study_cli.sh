#!/usr/bin/env bash
# A 20-job study of tiny specimens through the CLI client: wall time and every job's summary.
#   bench/study_cli.sh [BUILD_DIR] [WORKERS]
# Starts its own `porodem serve` on a free port with a temporary data folder, then runs
# `porodem study FILE --wait` (5 strain rates x 4 seeds, 16 x 16 mm, dry: the pore fluid
# is swept once the coupled model is in the build).
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_build "${1:-}"
workers="${2:-2}"

data="$(mktemp -d)"
"$porodem" serve --port 0 --data "$data" --workers "$workers" >"$data/serve.out" 2>"$data/serve.err" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$data"' EXIT
for _ in $(seq 100); do grep -q "listening on" "$data/serve.out" 2>/dev/null && break; sleep 0.1; done
url="$(grep -o 'http://127.0.0.1:[0-9]*' "$data/serve.out")"
[[ -n "$url" ]] || { echo "study_cli: the service did not start" >&2; cat "$data/serve.err" >&2; exit 1; }

cat >"$data/study.json" <<'JSON'
{"base": {"width_mm": 16, "height_mm": 16, "notch_depth_mm": 1.0},
 "sweep": {"strain_rate_per_s": [0.2, 0.5, 1.0, 2.0, 5.0], "seed": [1, 2, 3, 4]}}
JSON
echo "porodem $("$porodem" --version), $(nproc) cores, $workers workers"
start=$(date +%s.%N)
"$porodem" study "$data/study.json" --server "$url" --wait
end=$(date +%s.%N)
echo "wall time of \`porodem study --wait\` (submit to summary): $(python3 -c "print(f'{$end - $start:.2f}')") s"
echo
echo "every job's summary (porodem run --json fields):"
curl -s "$url/api/v1/jobs?limit=100" >"$data/jobs.json"
python3 - "$data/jobs.json" <<'PY'
import json, sys
jobs = json.load(open(sys.argv[1]))["jobs"]
keys = ["tensile_strength_mpa", "strain_at_peak_percent", "elastic_modulus_gpa", "particles",
        "bonds", "steps", "wall_s", "stop_reason"]
print("job  rate  seed  status     " + "  ".join(keys))
for j in jobs:
    s = j["summary"] or {}
    cells = [f"{s[k]:.6g}" if isinstance(s.get(k), float) else str(s.get(k)) for k in keys]
    print(f"{j['id']:3d}  {j['params']['strain_rate_per_s']:4g}  {j['seed']:4d}  {j['status']:9s}  " + "  ".join(cells))
ok = sum(j["status"] == "succeeded" for j in jobs)
total = sum((j["summary"] or {}).get("wall_s", 0) for j in jobs)
print(f"{ok}/{len(jobs)} succeeded; sum of the jobs' own wall times {total:.2f} s")
sys.exit(0 if ok == len(jobs) == 20 else 1)
PY
