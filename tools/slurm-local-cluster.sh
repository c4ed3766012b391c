#!/usr/bin/env bash
# A single-node Slurm cluster in one directory, for trying `ebba kb generate --slurm` on one
# machine and for its test: munged with its own key and socket, slurmctld and slurmd on a
# generated slurm.conf (own ports, state and spool directories, no accounting daemon, no
# cgroups, no systemd). Needs root and Debian's munge, slurmctld, slurmd and slurm-client.
#
#   tools/slurm-local-cluster.sh start DIR [--cpus N]   start; prints `export SLURM_CONF=...`
#   tools/slurm-local-cluster.sh stop DIR               stop the daemons started in DIR
#   tools/slurm-local-cluster.sh status DIR             sinfo of the cluster
#
# Everything the cluster writes stays in DIR (logs in DIR/log). The clients find it through
# SLURM_CONF=DIR/slurm.conf; the munge socket is named in slurm.conf (AuthInfo).
set -euo pipefail

die() {
  printf 'slurm-local-cluster: %s\n' "$*" >&2
  exit 1
}

usage() {
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

[ $# -ge 2 ] || usage
cmd=$1
dir=$2
shift 2
cpus=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --cpus)
      [ $# -ge 2 ] || die "--cpus needs a number"
      cpus=$2
      shift 2
      ;;
    *) die "unknown option '$1'" ;;
  esac
done
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus must be a positive integer, not '$cpus'"

stop_pidfile() {
  local f=$1 pid
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

# A TCP port nobody listens on, from a range above the usual services.
free_port() {
  local p used
  used=$(ss -Htan 2>/dev/null | awk '{print $4}' | sed 's/.*://' | sort -u)
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 20000))
    grep -qx "$p" <<<"$used" || {
      echo "$p"
      return
    }
  done
  die "no free TCP port found"
}

case "$cmd" in
  start)
    [ "$(id -u)" -eq 0 ] || die "needs root (slurmd starts jobs as their user)"
    for b in munged slurmctld slurmd sinfo; do
      command -v "$b" >/dev/null 2>&1 ||
        die "'$b' not found: install Debian's munge slurmctld slurmd slurm-client"
    done
    mkdir -p "$dir"
    dir=$(cd "$dir" && pwd)
    [ -e "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null &&
      die "a cluster is already running in $dir (stop it first)"
    mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
    chmod 700 "$dir/munge"
    host=$(hostname -s)
    # munge: its own key, socket, pid and seed files (not the system's /etc/munge).
    umask 077
    head -c 1024 /dev/urandom >"$dir/munge/munge.key"
    umask 022
    munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
      --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
      --log-file="$dir/log/munged.log" --force ||
      die "munged did not start (see $dir/log/munged.log)"
    ctld_port=$(free_port)
    slurmd_port=$(free_port)
    while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
    cat >"$dir/slurm.conf" <<EOF
# Written by tools/slurm-local-cluster.sh: one node ($host) with $cpus CPUs.
ClusterName=ebba
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=10
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -f "$SLURM_CONF" -i ||
      die "slurmctld did not start (see $dir/log/slurmctld.log)"
    slurmd -f "$SLURM_CONF" ||
      die "slurmd did not start (see $dir/log/slurmd.log)"
    # Ready when the node takes jobs.
    for _ in $(seq 150); do
      state=$(sinfo -h -N -o '%t' 2>/dev/null | head -1 || true)
      case "$state" in
        idle* | mix* | alloc*)
          printf 'export SLURM_CONF=%s\n' "$SLURM_CONF"
          exit 0
          ;;
      esac
      sleep 0.2
    done
    die "the node did not become idle within 30 s (state '${state:-none}'; logs in $dir/log)"
    ;;
  stop)
    [ -d "$dir" ] || exit 0
    stop_pidfile "$dir/slurmd.pid"
    stop_pidfile "$dir/slurmctld.pid"
    stop_pidfile "$dir/munge/munged.pid"
    ;;
  status)
    SLURM_CONF="$dir/slurm.conf" sinfo
    ;;
  *) usage ;;
esac
