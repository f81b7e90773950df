#!/usr/bin/env bash
# Requests per second and p99 latency of the job status and curve endpoints, with the
# workers idle and while both workers compute. Target: p99 < 50 ms while computing.
#   bench/api_load.sh [BUILD_DIR] [DURATION_S]      (needs wrk: apt-get install wrk)
# Starts its own `porodem serve --workers 2` on a free port with a temporary data folder.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_build "${1:-}"
duration="${2:-10}"
command -v wrk >/dev/null || { echo "api_load: wrk is not installed (apt-get install wrk)" >&2; exit 2; }

data="$(mktemp -d)"
out="$data/serve.out"
"$porodem" serve --port 0 --data "$data" --workers 2 >"$out" 2>"$data/serve.err" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$data"' EXIT
for _ in $(seq 100); do grep -q "listening on" "$out" 2>/dev/null && break; sleep 0.1; done
url="$(grep -o 'http://127.0.0.1:[0-9]*' "$out")"
[[ -n "$url" ]] || { echo "api_load: the service did not start" >&2; cat "$data/serve.err" >&2; exit 1; }

json_field() { python3 -c "import json,sys; print(json.load(sys.stdin)$1)"; }
wait_status() {  # job id, wanted status
  for _ in $(seq 600); do
    [[ "$(curl -s "$url/api/v1/jobs/$1" | json_field "['status']")" == "$2" ]] && return 0
    sleep 0.1
  done
  echo "api_load: job $1 never reached $2" >&2; exit 1
}

# The job whose status and curve are requested: small, finished.
id="$(curl -s -X POST "$url/api/v1/jobs" -H 'Content-Type: application/json' -d '{"width_mm": 16, "height_mm": 16, "notch_depth_mm": 1.0, "strain_rate_per_s": 0.3}' | json_field "['id']")"
wait_status "$id" succeeded
points="$(curl -s "$url/api/v1/jobs/$id/curve" | json_field "['count']")"

results=()
p99=""
measure() {  # label path; sets p99
  local report rps errors
  report="$(wrk -t1 -c8 -d"${duration}s" --latency "$url$2")"
  rps="$(awk '/Requests\/sec/ {print $2}' <<<"$report")"
  p99="$(awk '$1 == "99%" {print $2}' <<<"$report")"
  errors="$(awk '/Non-2xx|Socket errors/ {print}' <<<"$report")"
  results+=("$(printf '%-10s %-28s %10s req/s   p99 %8s  %s' "$1" "$2" "$rps" "$p99" "$errors")")
}
to_ms() {  # wrk latency ("812.00us", "3.21ms", "1.02s") -> milliseconds
  python3 -c "import sys,re; v,u=re.match(r'([\d.]+)(\w+)', sys.argv[1]).groups(); print(float(v)*{'us':1e-3,'ms':1,'s':1e3,'m':6e4}[u])" "$1"
}

measure idle "/api/v1/jobs/$id"
measure idle "/api/v1/jobs/$id/curve"

# Keep both workers busy for longer than the two measurements: a study of slow jobs.
curl -s -X POST "$url/api/v1/studies" -H 'Content-Type: application/json' -d '{"base": {"width_mm": 40, "height_mm": 40, "strain_rate_per_s": 0.05, "stop_stress_fraction": 0}, "sweep": {"seed": [11, 12, 13, 14, 15, 16]}}' >/dev/null
for _ in $(seq 200); do
  [[ "$(curl -s "$url/healthz" | json_field "['running']")" == "2" ]] && break
  sleep 0.1
done
measure computing "/api/v1/jobs/$id"
busy_status="$p99"
measure computing "/api/v1/jobs/$id/curve"
busy_curve="$p99"
running_after="$(curl -s "$url/healthz" | json_field "['running']")"

echo "porodem $("$porodem" --version), $(nproc) cores, wrk -t1 -c8 -d${duration}s, curve of $points points"
printf '%s\n' "${results[@]}"
echo "workers running at the end of the computing runs: $running_after (must be 2)"
worst="$(python3 -c "print(max($(to_ms "$busy_status"), $(to_ms "$busy_curve")))")"
if python3 -c "import sys; sys.exit(0 if $worst < 50 and $running_after == 2 else 1)"; then
  echo "PASS: p99 while computing ${worst} ms < 50 ms"
else
  echo "FAIL: p99 while computing ${worst} ms (target < 50 ms), running $running_after"
  exit 1
fi
