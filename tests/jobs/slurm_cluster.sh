#!/usr/bin/env bash
# A one-node Slurm cluster on localhost in a temporary folder, for the Slurm executor's tests
# and bench/slurm_vs_local.sh. Uses Debian's slurmctld, slurmd and slurm-client (installed
# with apt when missing and running as root); no munge, no slurmdbd, no system files touched.
#
#   slurm_cluster.sh start DIR [CPUS]   write DIR/slurm.conf, start both daemons, wait until
#                                       the node is idle; prints `SLURM_CONF=DIR/slurm.conf`
#   slurm_cluster.sh stop DIR           stop the daemons by the PIDs in DIR (never by name)
#   slurm_cluster.sh status DIR         exit 0 when the controller answers
#   slurm_cluster.sh probe DIR          start and stop a cluster once; write DIR/verdict:
#                                       "ok", or "unavailable: <why>". Exit 0, except under
#                                       CI=true when the cluster does not start. The CTest
#                                       fixture of the Slurm tests (tests/CMakeLists.txt):
#                                       they read the verdict instead of each trying again.
#
# Clients (sbatch, squeue, scontrol, scancel, sacct -c) find the cluster through SLURM_CONF.
# Why these settings: auth/none and cred/none need no munge key; proctrack/linuxproc and
# task/none need no cgroups (containers rarely delegate them); jobcomp/filetxt keeps every
# final state and exit code, which `sacct -c` reads without slurmdbd; the node is named
# localhost because slurmd -N localhost does not depend on the machine's host name.
# On failure the last lines of both daemon logs go to stderr, the last line of stderr is
# "slurm_cluster: <what failed>: <the daemon's own error lines>" and the exit status is
# non-zero, so a caller can print why and skip (or fail, under CI).
set -euo pipefail

die() { echo "slurm_cluster: $*" >&2; exit 1; }

ensure_packages() {
  local missing=() p
  for p in slurmctld slurmd slurm-client; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  [[ $(id -u) -eq 0 ]] || die "packages ${missing[*]} missing and not root"
  echo "slurm_cluster: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >&2 || die "apt-get update failed"
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2 || die "apt-get install failed"
}

# A TCP port nobody listens on, above the ephemeral range's usual start.
free_port() {
  local used port
  used="$(ss -Htan 2>/dev/null | awk '{print $4}' | sed 's/.*://' | sort -u)"
  for _ in $(seq 200); do
    port=$((20000 + RANDOM % 20000))
    grep -qx "$port" <<<"$used" || { echo "$port"; return; }
  done
  die "no free port"
}

log_tails() {
  local dir="$1" f
  for f in "$dir"/log/slurmctld.log "$dir"/log/slurmd.log; do
    [[ -f "$f" ]] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
  done
}

# The daemon's own words: its error and fatal lines (log file and stderr), on one line.
daemon_reason() {
  local dir="$1" name="$2" lines
  lines="$(cat "$dir/log/$name.log" "$dir/log/$name.stderr" 2>/dev/null |
           grep -iE 'error|fatal|fail' | tail -n 3 | tr '\n' ' ' | sed 's/ *$//')"
  echo "${lines:-no error in $dir/log/$name.log}"
}

pid_alive() { [[ -f "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

# Jobs first (slurmstepd and the tasks would outlive the daemons), then both daemons at once
# (each takes a second or two to shut down), SIGKILL after 5 s.
stop_cluster() {
  local dir="$1" f pids=()
  if pid_alive "$dir/run/slurmctld.pid"; then
    export SLURM_CONF="$dir/slurm.conf"
    scancel --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 50); do
      [[ -z "$(squeue -h -t running,completing -o %i 2>/dev/null)" ]] && break
      sleep 0.1
    done
  fi
  for f in "$dir"/run/slurmd.pid "$dir"/run/slurmctld.pid; do
    [[ -f "$f" ]] || continue
    pids+=("$(cat "$f")")
    kill -TERM "${pids[-1]}" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  rm -f "$dir"/run/slurmd.pid "$dir"/run/slurmctld.pid
}

start_cluster() {
  local dir="$1" cpus="${2:-$(nproc)}"
  ensure_packages
  [[ $(id -u) -eq 0 ]] || die "slurmd must run as root (it starts jobs as their users)"
  command -v slurmctld >/dev/null && command -v slurmd >/dev/null || die "slurmctld/slurmd not found"
  mkdir -p "$dir"/{state,spool,run,log}
  dir="$(cd "$dir" && pwd)"
  pid_alive "$dir/run/slurmctld.pid" && die "a cluster already runs in $dir"

  local ctld_port slurmd_port mem
  ctld_port="$(free_port)"
  slurmd_port="$(free_port)"
  [[ "$ctld_port" != "$slurmd_port" ]] || slurmd_port=$((ctld_port + 1))
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))

  cat >"$dir/slurm.conf" <<EOF
# One-node test cluster written by tests/jobs/slurm_cluster.sh.
ClusterName=porodem-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
MpiDefault=none
ReturnToService=2
MinJobAge=300
KillWait=2
InactiveLimit=0
Waittime=0
SlurmdTimeout=30
SlurmctldTimeout=30
MessageTimeout=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SlurmdParameters=config_overrides
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
# A job in "urgent" preempts the jobs of "debug" and Slurm requeues them, as a lab's
# high-priority partition would (the Slurm tests' preemption case); nothing else goes there.
PreemptType=preempt/partition_prio
PreemptMode=REQUEUE
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP PriorityTier=1
PartitionName=urgent Nodes=localhost MaxTime=INFINITE State=UP PriorityTier=2 PreemptMode=OFF
EOF
  : >"$dir/log/jobcomp.txt"
  export SLURM_CONF="$dir/slurm.conf"

  # -c: start clean, whatever an earlier cluster in this folder left.
  slurmctld -c -f "$SLURM_CONF" 2>"$dir/log/slurmctld.stderr" ||
    { log_tails "$dir"; die "slurmctld did not start: $(daemon_reason "$dir" slurmctld)"; }
  slurmd -N localhost -f "$SLURM_CONF" 2>"$dir/log/slurmd.stderr" ||
    { stop_cluster "$dir"; log_tails "$dir"; die "slurmd did not start: $(daemon_reason "$dir" slurmd)"; }

  local state=""
  for _ in $(seq 150); do
    state="$(sinfo -h -N -n localhost -o '%T' 2>/dev/null || true)"
    [[ "$state" == idle* ]] && { echo "SLURM_CONF=$SLURM_CONF"; return 0; }
    sleep 0.1
  done
  log_tails "$dir"
  stop_cluster "$dir"
  die "node not idle after 15 s (state '${state:-none}'): $(daemon_reason "$dir" slurmd)"
}

probe_cluster() {
  local dir="$1" err
  rm -rf "$dir/cluster"
  mkdir -p "$dir"
  if err="$(start_cluster "$dir/cluster" 2>&1 >/dev/null)"; then
    (stop_cluster "$dir/cluster")
    echo ok >"$dir/verdict"
    echo "slurm_cluster: the one-node cluster starts" >&2
    return 0
  fi
  echo "$err" >&2
  local why
  why="$(grep '^slurm_cluster: ' <<<"$err" | tail -n 1 | sed 's/^slurm_cluster: //')"
  echo "unavailable: ${why:-start failed}" >"$dir/verdict"
  if [[ "${CI:-}" == "true" ]]; then
    echo "slurm_cluster: CI=true and the cluster did not start: $why" >&2
    return 1
  fi
  echo "slurm_cluster: the Slurm tests will skip: $why" >&2
}

cmd="${1:-}"
dir="${2:-}"
[[ -n "$cmd" && -n "$dir" ]] || die "usage: $0 start|stop|status DIR [CPUS]"
case "$cmd" in
  start) start_cluster "$dir" "${3:-}" ;;
  stop) stop_cluster "$dir" ;;
  status) SLURM_CONF="$dir/slurm.conf" scontrol ping >/dev/null 2>&1 ;;
  probe) probe_cluster "$dir" ;;
  *) die "unknown command $cmd" ;;
esac
