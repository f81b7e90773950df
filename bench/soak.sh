#!/usr/bin/env bash
# Soak: `porodem serve` under a bounded stream of submits, cancels and reads from several
# clients, killed with SIGKILL and restarted every few minutes; then checks that no job was
# lost, none ran twice to completion, every succeeded result is readable, and the server's
# memory and open files stayed flat. Exits 1 when a check fails (the data folder is kept).
#   SOAK_MINUTES=20 bench/soak.sh [BUILD_DIR]
# Settings (environment): SOAK_MINUTES (20), SOAK_CLIENTS (4), SOAK_MAX_SUBMITS (bounded
# total, default 60 per minute), SOAK_KILL_EVERY_S (180), SOAK_MAX_QUEUED (8: a client
# submits only while fewer jobs wait, so the queue stays short and the run measures the
# service, not a backlog), SOAK_DRAIN_S (300: how long the end waits for the queue),
# SOAK_LONG_EVERY (4: one submit in this many is a long wet quasi-static job, about 10 s of
# run, so that kills land in long runs; 0: none), SOAK_CHECKPOINT_S (3: the server's
# --checkpoint-interval). A long job caught running by a kill must resume from its
# checkpoint, losing at most one checkpoint interval of work (plus the 1 s the stored
# progress may lag).
# Needs curl, python3 and sqlite3.
set -uo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_build "${1:-}"
minutes="${SOAK_MINUTES:-20}"
clients="${SOAK_CLIENTS:-4}"
max_submits="${SOAK_MAX_SUBMITS:-$((minutes * 60))}"
kill_every="${SOAK_KILL_EVERY_S:-180}"
max_queued="${SOAK_MAX_QUEUED:-8}"
drain_s="${SOAK_DRAIN_S:-300}"
long_every="${SOAK_LONG_EVERY:-4}"
checkpoint_s="${SOAK_CHECKPOINT_S:-3}"
for tool in curl python3 sqlite3 shuf; do
  command -v "$tool" >/dev/null || { echo "soak: needs $tool" >&2; exit 2; }
done
[[ "$long_every" =~ ^[0-9]+$ && "$long_every" -le 1000 ]] || { echo "soak: SOAK_LONG_EVERY must be a whole number in [0, 1000], got \"$long_every\"" >&2; exit 2; }
for v in "$minutes" "$clients" "$max_submits" "$kill_every" "$max_queued" "$drain_s" "$checkpoint_s"; do
  [[ "$v" =~ ^[0-9]+$ && "$v" -ge 1 && "$v" -le 100000 ]] || { echo "soak: settings must be whole numbers in [1, 100000], got \"$v\"" >&2; exit 2; }
done

work="$(mktemp -d /tmp/porodem-soak.XXXXXX)"
data="$work/data"
mkdir -p "$data" "$work/clients"
# A fixed port across restarts, so that the clients keep their URL.
port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
url="http://127.0.0.1:$port"
pid=""
lives=0
start_server() {
  lives=$((lives + 1))
  "$porodem" serve --port "$port" --data "$data" --workers 2 --checkpoint-interval "$checkpoint_s" \
    >"$work/serve.$lives.out" 2>"$work/serve.$lives.err" &
  pid=$!
  echo "$pid" >"$work/server.pid"
  for _ in $(seq 300); do
    curl -sf "$url/healthz" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  echo "soak: the service did not start (life $lives):" >&2
  cat "$work/serve.$lives.err" >&2
  return 1
}
cleanup() {
  [[ -n "$pid" ]] && kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
  for c in "${client_pids[@]:-}"; do [[ -n "$c" ]] && kill "$c" 2>/dev/null; done
  [[ -n "${sampler_pid:-}" ]] && kill "$sampler_pid" 2>/dev/null
}
trap cleanup EXIT
start_server || exit 1

deadline=$(($(date +%s) + minutes * 60))
echo "$deadline" >"$work/deadline"
: >"$work/submit.tickets"

# One client: submits small unique jobs (unique seeds, so nothing is reused and every job
# really runs), cancels about one in five, reads job lists, single jobs and curves.
client() {
  local n="$1" dir="$work/clients/$1" i=0 seed body id code
  mkdir -p "$dir"
  : >"$dir/ids"; : >"$dir/cancelled"
  while (($(date +%s) < deadline)); do
    i=$((i + 1))
    queued="$(curl -s -m 5 "$url/healthz" | sed -n 's/.*"queued":\([0-9]*\).*/\1/p')"
    if [[ -n "$queued" && "$queued" -lt "$max_queued" ]]; then
      # The submit budget: one line per submit attempt, shared by every client (O_APPEND).
      echo "$n" >>"$work/submit.tickets"
      if (($(wc -l <"$work/submit.tickets") <= max_submits)); then
        seed=$((n * 1000000 + i))
        body="{\"width_mm\": 8, \"height_mm\": 8, \"strain_rate_per_s\": 1.0, \"seed\": $seed}"
        if ((long_every > 0 && i % long_every == 0)); then
          body="{\"width_mm\": 20, \"height_mm\": 20, \"strain_rate_per_s\": 0.1, \"saturation\": 1.0, \"seed\": $seed}"
        fi
        resp="$(curl -s -m 10 -w '\n%{http_code}' -X POST "$url/api/v1/jobs" -H 'Content-Type: application/json' -d "$body")"
        code="${resp##*$'\n'}"
        id="$(python3 -c 'import json,sys; print(json.loads(sys.stdin.read().strip().rsplit("\n",1)[0])["id"])' <<<"$resp" 2>/dev/null)"
        if [[ "$code" == 201 && -n "$id" ]]; then
          echo "$id" >>"$dir/ids"
          if ((RANDOM % 5 == 0)); then
            sleep "0.$((RANDOM % 8))"
            [[ "$(curl -s -m 5 -o /dev/null -w '%{http_code}' -X DELETE "$url/api/v1/jobs/$id")" == 200 ]] &&
              echo "$id" >>"$dir/cancelled"
          fi
        fi
      fi
    fi
    curl -s -m 5 -o /dev/null "$url/api/v1/jobs?limit=50&offset=$((RANDOM % 20))"
    if [[ -s "$dir/ids" ]]; then
      id="$(shuf -n 1 "$dir/ids")"
      curl -s -m 5 -o /dev/null "$url/api/v1/jobs/$id"
      curl -s -m 5 -o /dev/null "$url/api/v1/jobs/$id/curve"
    fi
    sleep "0.$((2 + RANDOM % 6))"
  done
}
client_pids=()
for n in $(seq "$clients"); do
  client "$n" &
  client_pids+=($!)
done

# RSS [kB] and open files of the server every 5 s, with the life it belongs to.
echo "t_s life rss_kb fds" >"$work/samples"
t0=$(date +%s)
(
  while (($(date +%s) < deadline + drain_s)); do
    p="$(cat "$work/server.pid" 2>/dev/null)"
    life="$(ls "$work"/serve.*.out 2>/dev/null | wc -l)"
    rss="$(awk '/^VmRSS/ {print $2}' "/proc/$p/status" 2>/dev/null)"
    fds="$(ls "/proc/$p/fd" 2>/dev/null | wc -l)"
    [[ -n "$rss" ]] && echo "$(($(date +%s) - t0)) $life $rss $fds" >>"$work/samples"
    sleep 5
  done
) &
sampler_pid=$!

# The killer: SIGKILL mid-run, every kill_every seconds, noting what was unfinished then.
kills=0
next_kill=$((t0 + kill_every))
crashes=0
while (($(date +%s) < deadline)); do
  sleep 1
  if ! kill -0 "$pid" 2>/dev/null; then
    # Died without being killed: a failure of the run, reported at the end; restart it so
    # that the other checks still mean something.
    crashes=$((crashes + 1))
    wait "$pid" 2>/dev/null
    echo "soak: the server (life $lives) died by itself; restarting" >&2
    start_server || exit 1
  fi
  if (($(date +%s) >= next_kill && $(date +%s) < deadline - 30)); then
    kills=$((kills + 1))
    kill -9 "$pid"
    wait "$pid" 2>/dev/null
    # What the store held unfinished at the kill (committed state; the server is gone).
    sqlite3 "$data/porodem.db" "SELECT id FROM jobs WHERE status IN ('queued', 'running')" >"$work/kill.$kills.unfinished"
    # And how far the running ones had got (the stored progress lags by at most 1 s).
    sqlite3 -separator ' ' "$data/porodem.db" "SELECT id, progress_steps, progress_steps_per_s FROM jobs WHERE status = 'running'" >"$work/kill.$kills.running"
    echo "soak: kill -9 number $kills at $(($(date +%s) - t0)) s" >&2
    start_server || exit 1
    next_kill=$(($(date +%s) + kill_every))
  fi
done
for c in "${client_pids[@]}"; do wait "$c"; done
client_pids=()

# Let the queue run dry, then check.
drain_end=$(($(date +%s) + drain_s))
while (($(date +%s) < drain_end)); do
  h="$(curl -s -m 5 "$url/healthz")"
  [[ "$h" == *'"queued":0'* && "$h" == *'"running":0'* ]] && break
  sleep 1
done
sleep 6  # one more sample of the idle server
kill "$sampler_pid" 2>/dev/null

python3 - "$work" "$url" "$kills" "$lives" "$(($(date +%s) - t0))" "$crashes" <<'EOF'
import glob, json, os, sys, urllib.request, urllib.error
work, url, kills, lives, elapsed = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
crashes = int(sys.argv[6])
def get(path):
    try:
        with urllib.request.urlopen(url + path, timeout=30) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()
failures = [f"the server died by itself {crashes} times"] if crashes else []
ids, cancelled = [], set()
for d in glob.glob(work + "/clients/*"):
    ids += [int(x) for x in open(d + "/ids").read().split()]
    cancelled |= {int(x) for x in open(d + "/cancelled").read().split()}
tickets = sum(1 for _ in open(work + "/submit.tickets"))
# Unfinished at each kill: a job may start again once per kill it was caught by.
caught = {}
for f in glob.glob(work + "/kill.*.unfinished"):
    for x in open(f).read().split():
        caught.setdefault(int(x), set()).add(f)
jobs, status_count, max_attempts = {}, {}, 0
for i in ids:
    code, body = get(f"/api/v1/jobs/{i}")
    if code != 200:
        failures.append(f"job {i}: the client got it back, now GET says {code} (lost)")
        continue
    j = json.loads(body)
    jobs[i] = j
    status_count[j["status"]] = status_count.get(j["status"], 0) + 1
    max_attempts = max(max_attempts, j["attempts"])
    if j["status"] in ("queued", "running"):
        failures.append(f"job {i}: still {j['status']} after the drain")
    if j["attempts"] > 1 + len(caught.get(i, ())):
        failures.append(f"job {i}: {j['attempts']} attempts but unfinished at only {len(caught.get(i, ()))} kills (ran twice?)")
    if i in cancelled and j["status"] != "cancelled":
        failures.append(f"job {i}: the cancel was answered 200, now it is {j['status']}")
results = os.path.join(work, "data", "results")
h5 = {int(os.path.basename(p)[:-3]) for p in glob.glob(results + "/*.h5")}
parts = glob.glob(results + "/*.part")
succeeded = {i for i, j in jobs.items() if j["status"] == "succeeded"}
if parts:
    failures.append(f"{len(parts)} .part files left behind")
# One result file per job that completed, none for the others: a job that completed twice
# (or a cancelled run that finished anyway) leaves a file it should not.
stray = h5 - succeeded - (h5 - set(ids))  # files of our jobs that did not succeed
if stray:
    failures.append(f"result files of jobs that did not succeed: {sorted(stray)[:10]}")
missing = succeeded - h5
if missing:
    failures.append(f"succeeded jobs without a result file: {sorted(missing)[:10]}")
unreadable = 0
for i in sorted(succeeded):
    code, body = get(f"/api/v1/jobs/{i}/curve")
    if code != 200 or json.loads(body).get("count", 0) <= 0:
        unreadable += 1
        failures.append(f"job {i}: curve GET {code}")
# Long runs caught by exactly one kill: resumed, and the work lost is at most one
# checkpoint interval (plus the stored progress's lag).
checkpoint_s = float(os.environ.get("SOAK_CHECKPOINT_S", "3"))
at_kill = {}
for f in glob.glob(work + "/kill.*.running"):
    for line in open(f).read().splitlines():
        i, steps, rate = line.split()
        at_kill.setdefault(int(i), []).append((int(steps), float(rate)))
lost_s, resumed_long, long_caught = [], 0, 0
for i, seen in at_kill.items():
    j = jobs.get(i)
    if not j or len(seen) != 1 or j["status"] != "succeeded" or j["params"].get("saturation", 0) == 0:
        continue
    long_caught += 1
    steps, rate = seen[0]
    if rate <= 0:
        continue  # caught before its first progress report
    if j.get("resumes", 0) >= 1 and j.get("resumed_from_step") is not None:
        resumed_long += 1
        lost = (steps - j["resumed_from_step"]) / rate
    else:
        lost = steps / rate  # no checkpoint yet: it started again from step 0
    lost_s.append(lost)
    if lost > checkpoint_s + 1.5:
        failures.append(f"job {i}: lost {lost:.1f} s of work at a kill (checkpoint interval {checkpoint_s} s)")
samples = [l.split() for l in open(work + "/samples").read().splitlines()[1:]]
samples = [(int(t), int(life), int(rss), int(fd)) for t, life, rss, fd in samples]
def figures(col):
    v = [s[col] for s in samples]
    return (v[0], v[-1], max(v)) if v else (0, 0, 0)
rss, fds = figures(2), figures(3)
# Flat: per server life, the last sample is within 50 % + 20 MB of that life's first
# sample after 20 s of warm-up, and the open files within 20 of it.
by_life = {}
for s in samples:
    by_life.setdefault(s[1], []).append(s)
life_lines = []
for life, ss in sorted(by_life.items()):
    warm = [s for s in ss if s[0] - ss[0][0] >= 20] or ss
    first, last = warm[0], ss[-1]
    life_lines.append(f"  life {life}: {ss[-1][0] - ss[0][0]} s sampled, RSS {first[2]//1024} -> {last[2]//1024} MB "
                      f"(max {max(s[2] for s in ss)//1024}), open files {first[3]} -> {last[3]} (max {max(s[3] for s in ss)})")
    if last[2] > first[2] * 1.5 + 20 * 1024:
        failures.append(f"life {life}: RSS grew {first[2]} -> {last[2]} kB")
    if last[3] > first[3] + 20:
        failures.append(f"life {life}: open files grew {first[3]} -> {last[3]}")
print(f"soak: {elapsed} s, {len(glob.glob(work + '/clients/*'))} clients, {kills} kill -9 + restart ({lives} server lives)")
print(f"  submit attempts {tickets} (bound {os.environ.get('SOAK_MAX_SUBMITS', 'default')}), jobs the clients got back {len(ids)}, "
      f"cancels answered 200 {len(cancelled)}")
print(f"  final states: {json.dumps(status_count, sort_keys=True)}; max attempts {max_attempts}; "
      f"jobs restarted after a kill {sum(1 for j in jobs.values() if j['attempts'] > 1)}")
print(f"  result files {len(h5)} for {len(succeeded)} succeeded jobs; curves unreadable {unreadable}")
print(f"  long wet runs caught by one kill {long_caught}, resumed from a checkpoint {resumed_long}; work lost per kill "
      f"max {max(lost_s, default=0):.1f} s, mean {sum(lost_s) / len(lost_s) if lost_s else 0:.1f} s (checkpoint interval {checkpoint_s:g} s)")
print(f"  RSS kB first/last/max {rss[0]}/{rss[1]}/{rss[2]}; open files first/last/max {fds[0]}/{fds[1]}/{fds[2]}")
print("\n".join(life_lines))
if failures:
    print(f"soak: FAILED ({len(failures)}):")
    for f in failures[:40]:
        print("  " + f)
    print(f"  (kept {work})")
    sys.exit(1)
print("soak: every check passed")
EOF
rc=$?
[[ $rc -eq 0 ]] && rm -rf "$work"
exit $rc
