#!/usr/bin/env bash
# The same 8-job study (tiny dry specimens, seeds 1-8) through `porodem serve` twice: with
# the local executor (worker threads) and with the Slurm executor on a one-node cluster
# started here (tests/jobs/slurm_cluster.sh). Checks that every job's summary is identical
# (the wall-clock figures aside) and prints both wall times, submission to last job done.
#
#   bench/slurm_vs_local.sh [PORODEM_BINARY]     default build/porodem; run as root
#
# Environment: WORKERS (default 2): local workers = Slurm array throttle = cluster CPUs, so
# both executors get the same cores; WIDTH_MM (default 10): specimen size; ROUNDS (default
# 1): local-then-slurm rounds, each on fresh data folders (a machine shared with builds
# gives noisy times); KEEP=1 keeps the work folder. Exit status 1 when the summaries differ
# or a job fails.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bin="$(realpath "${1:-$root/build/porodem}")"
workers="${WORKERS:-2}"
width="${WIDTH_MM:-10}"
rounds="${ROUNDS:-1}"
work="$(mktemp -d /tmp/porodem-slurm-bench.XXXXXX)"
pids=()

cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  "$root/tests/jobs/slurm_cluster.sh" stop "$work/cluster" || true
  [[ "${KEEP:-0}" == 1 ]] && echo "work folder kept: $work" || rm -rf "$work"
}
trap cleanup EXIT

cat >"$work/study.json" <<EOF
{"base": {"width_mm": $width, "height_mm": $width, "notch_depth_mm": 1.0,
          "max_strain_percent": 0.03, "snapshot_interval_strain_percent": 0.01},
 "sweep": {"seed": [1, 2, 3, 4, 5, 6, 7, 8]}}
EOF

# Starts `porodem serve` on a free port; sets url and pid (no subshell, so that cleanup
# knows every server).
start_service() {
  local name="$1"; shift
  "$bin" serve --port 0 --data "$work/$name-data" --workers "$workers" "$@" >"$work/$name.log" 2>&1 &
  pid=$!
  pids+=("$pid")
  url=""
  for _ in $(seq 100); do
    url="$(grep -o 'http://[0-9.]*:[0-9]*' "$work/$name.log" | head -1 || true)"
    [[ -n "$url" ]] && return
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  echo "bench: porodem serve ($name) did not start:" >&2
  cat "$work/$name.log" >&2
  exit 1
}

field() { python3 -c "import json, sys; print(json.load(sys.stdin)['$1'])"; }

# Submits the study to $url, waits for it, writes its jobs to $work/NAME.json, stops the
# server; prints the seconds.
run_study() {
  local name="$1" t0 t1 id status
  t0=$(date +%s.%N)
  id=$(curl -sf -X POST "$url/api/v1/studies" -H 'Content-Type: application/json' --data-binary @"$work/study.json" | field id)
  while :; do
    status=$(curl -sf "$url/api/v1/studies/$id" | field status)
    [[ "$status" == queued || "$status" == running ]] || break
    sleep 0.2
  done
  t1=$(date +%s.%N)
  curl -sf "$url/api/v1/jobs?study=$id&limit=100" >"$work/$name.json"
  curl -sf "$url/api/v1/studies/$id/summary" >"$work/$name-summary.json"
  kill -TERM "$pid" 2>/dev/null || true
  echo "$t1 - $t0" | bc
}

echo "binary: $bin ($("$bin" --version)); $(nproc) cores; $workers at a time; ${width} mm specimens"

eval "export $("$root/tests/jobs/slurm_cluster.sh" start "$work/cluster" "$workers")"
local_times=() slurm_times=()
for round in $(seq "$rounds"); do
  start_service "local$round" --executor local
  local_times+=("$(run_study "local$round")")
  start_service "slurm$round" --executor slurm --slurm-throttle "$workers" --slurm-poll 0.5
  slurm_times+=("$(run_study "slurm$round")")
  echo "round $round: local ${local_times[-1]} s, slurm ${slurm_times[-1]} s (load $(cut -d' ' -f1-3 /proc/loadavg))"
done

# Per seed: status and summary without the wall-clock fields; both must match exactly.
python3 - "$work/local1.json" "$work/slurm1.json" <<'EOF'
import json, sys
def jobs(path):
    out = {}
    for j in json.load(open(path))["jobs"]:
        s = {k: v for k, v in (j["summary"] or {}).items() if not k.startswith("wall_")}
        out[j["seed"]] = (j["status"], s, (j["summary"] or {}).get("wall_s"))
    return out
local, slurm = jobs(sys.argv[1]), jobs(sys.argv[2])
ok = sorted(local) == sorted(slurm) == list(range(1, 9))
print(f"{'seed':>4} {'f_t local':>10} {'f_t slurm':>10} {'E local':>8} {'E slurm':>8} "
      f"{'run s local':>11} {'run s slurm':>11}  same")
for seed in sorted(local):
    (ls, lsum, lw), (ss, ssum, sw) = local[seed], slurm.get(seed, (None, {}, None))
    same = ls == ss == "succeeded" and lsum == ssum
    ok &= same
    print(f"{seed:>4} {lsum.get('tensile_strength_mpa', float('nan')):>10.4f} "
          f"{ssum.get('tensile_strength_mpa', float('nan')):>10.4f} "
          f"{lsum.get('elastic_modulus_gpa', float('nan')):>8.3f} "
          f"{ssum.get('elastic_modulus_gpa', float('nan')):>8.3f} "
          f"{lw or 0:>11.2f} {sw or 0:>11.2f}  {'yes' if same else 'NO'}")
print("summaries identical" if ok else "SUMMARIES DIFFER")
sys.exit(0 if ok else 1)
EOF
echo "wall time, study submitted to last job done: local ${local_times[*]} s; slurm ${slurm_times[*]} s"
