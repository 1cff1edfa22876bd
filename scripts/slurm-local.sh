#!/usr/bin/env bash
# A one-node SLURM cluster on the loopback interface, for the tests and for trying
# `aidrive study --on slurm` without a real cluster (docs/cluster.md):
#
#   scripts/slurm-local.sh start  ROOTDIR   start munged, slurmctld and slurmd; returns
#                                           when the node takes jobs (idle)
#   scripts/slurm-local.sh stop   ROOTDIR   cancel every job, then stop the daemons by pid
#   scripts/slurm-local.sh status ROOTDIR   which daemons run; exit 0 only when all do
#
# Every file lives under ROOTDIR (configuration, munge key and socket, state, spool,
# logs, pid files); the daemons listen on 127.0.0.1 only, on two free ports picked at
# start, and run in the background without systemd as the user who starts them (root:
# slurmd starts the jobs). Clients (sbatch, squeue, aidrive study --on slurm) need
#   export SLURM_CONF=ROOTDIR/etc/slurm.conf
# which start prints as its last line. start on a running cluster does nothing; start on
# a stale ROOTDIR (daemons gone, pid files left, one daemon still up) stops what is left
# and starts afresh. stop on a stopped cluster does nothing. Needs slurm-wlm and munge
# (Debian 12: 22.05), ss (iproute2) and flock (util-linux).
set -euo pipefail

usage() {
  echo "usage: $0 start|stop|status ROOTDIR" >&2
  exit 2
}
die() {
  echo "slurm-local: $*" >&2
  exit 1
}
(($# == 2)) || usage
cmd=$1
case $cmd in start | stop | status) ;; *) usage ;; esac
mkdir -p "$2"
root=$(cd "$2" && pwd -P)
conf=$root/etc/slurm.conf
export SLURM_CONF=$conf
# One command at a time per ROOTDIR (two starts at once would start two of each daemon).
exec 9>"$root/.lock"
flock -w 120 9 || die "another slurm-local.sh holds $root/.lock"

# The pid of one of this cluster's daemons (munged, slurmctld, slurmd) from its pid
# file, if that process is alive (not a zombie) and was started with this ROOTDIR.
pid_of() {
  local f=$root/run/$1.pid pid
  [ -r "$f" ] || return 1
  pid=$(cat "$f" 2>/dev/null || true)
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  is_ours "$pid" || return 1
  echo "$pid"
}
is_ours() {
  local cmdline
  cmdline=$({ tr '\0' ' ' <"/proc/$1/cmdline"; } 2>/dev/null || true)
  [[ $cmdline == *"$root/"* ]]
}
all_running() {
  pid_of munged >/dev/null && pid_of slurmctld >/dev/null && pid_of slurmd >/dev/null
}

# Waits up to $1 seconds for the command "${@:2}" to succeed.
wait_for() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.1
  done
}

free_port() {
  local p
  for _ in $(seq 500); do
    p=$((20000 + RANDOM % 40000))
    # No socket of any state on it (ss lists listening and connected ones).
    if [ -z "$(ss -Htan "( sport = :$p )" 2>/dev/null)" ] && [ "$p" != "${1:-}" ]; then
      echo "$p"
      return
    fi
  done
  die "no free TCP port found"
}

write_conf() {
  local ctld_port=$1 slurmd_port=$2 node
  # The hardware line of this machine, under the name localhost on 127.0.0.1.
  node=$(slurmd -C 2>/dev/null | grep -m1 '^NodeName=' |
    sed -E 's/^NodeName=[^ ]+/NodeName=localhost NodeAddr=127.0.0.1/')
  [ -n "$node" ] || die "slurmd -C printed no NodeName line"
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster on 127.0.0.1.
ClusterName=aidrive-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$root/munge/munge.socket
StateSaveLocation=$root/state
SlurmdSpoolDir=$root/spool
SlurmctldPidFile=$root/run/slurmctld.pid
SlurmdPidFile=$root/run/slurmd.pid
SlurmctldLogFile=$root/log/slurmctld.log
SlurmdLogFile=$root/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$root/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=300
SchedulerParameters=batch_sched_delay=0
$node State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

ctld_up() { scontrol ping 2>/dev/null | grep -q 'is UP'; }
node_idle() { [ "$(sinfo -h -n localhost -o %T 2>/dev/null)" = idle ]; }
queue_empty() { [ -z "$(squeue -h -o %i 2>/dev/null)" ]; }

# Shows the end of a daemon's log and fails.
failed_start() {
  echo "slurm-local: $1 did not come up; the end of its log:" >&2
  tail -n 20 "$2" >&2 2>/dev/null || true
  stop_daemons
  exit 1
}

start_daemon() {  # name logfile command...
  local name=$1 log=$2
  shift 2
  # Its own session, no terminal and none of our descriptors: it outlives this script
  # and a Ctrl-C in the caller's terminal.
  setsid "$@" </dev/null >>"$log" 2>&1 9>&- &
  wait_for 10 pid_of "$name" >/dev/null || failed_start "$name" "$log"
}

start() {
  for p in munged mungekey slurmctld slurmd scontrol sinfo squeue scancel ss; do
    command -v "$p" >/dev/null || die "$p not found (Debian: apt-get install slurm-wlm munge iproute2)"
  done
  if all_running && ctld_up; then
    echo "slurm-local: already running in $root"
    echo "export SLURM_CONF=$conf"
    return
  fi
  stop_daemons  # whatever is left of an earlier start
  rm -rf "$root/state" "$root/spool" "$root/run" "$root/munge/munge.socket"*
  mkdir -p "$root/etc" "$root/state" "$root/spool" "$root/run" "$root/log" "$root/munge"
  # munged: every directory on the socket's path searchable by all, the key private.
  chmod 0755 "$root" "$root/munge"
  [ -s "$root/munge/munge.key" ] || mungekey -c -k "$root/munge/munge.key"
  chmod 0600 "$root/munge/munge.key"
  local ctld_port slurmd_port
  ctld_port=$(free_port)
  slurmd_port=$(free_port "$ctld_port")
  write_conf "$ctld_port" "$slurmd_port"
  # munged daemonizes itself; its pid file names the daemon.
  munged --socket="$root/munge/munge.socket" --key-file="$root/munge/munge.key" \
    --pid-file="$root/run/munged.pid" --log-file="$root/log/munged.log" \
    --seed-file="$root/munge/munged.seed" --force </dev/null >>"$root/log/munged.out" 2>&1 9>&- ||
    failed_start munged "$root/log/munged.log"
  wait_for 10 pid_of munged >/dev/null || failed_start munged "$root/log/munged.log"
  start_daemon slurmctld "$root/log/slurmctld.out" slurmctld -D -f "$conf"
  wait_for 30 ctld_up || failed_start slurmctld "$root/log/slurmctld.log"
  start_daemon slurmd "$root/log/slurmd.out" slurmd -D -N localhost -f "$conf"
  wait_for 30 node_idle || failed_start slurmd "$root/log/slurmd.log"
  echo "slurm-local: running in $root (slurmctld on 127.0.0.1:$ctld_port, slurmd on :$slurmd_port, partition local)"
  echo "export SLURM_CONF=$conf"
}

# TERM, up to 15 s, then KILL (and up to 5 s more).
stop_one() {
  local pid
  pid=$(pid_of "$1") || return 0
  kill -TERM "$pid" 2>/dev/null || true
  if ! wait_for 15 eval "! is_ours $pid"; then
    echo "slurm-local: $1 (pid $pid) ignored TERM for 15 s; killing it" >&2
    kill -KILL "$pid" 2>/dev/null || true
    wait_for 5 eval "! is_ours $pid" || die "$1 (pid $pid) does not end"
  fi
}

stop_daemons() {
  if [ -f "$conf" ] && pid_of slurmctld >/dev/null && ctld_up; then
    local jobs
    jobs=$(squeue -h -o %F 2>/dev/null | sort -u || true)
    # scancel also ends the jobs' slurmstepd and their children.
    [ -z "$jobs" ] || scancel $jobs 2>/dev/null || true
    wait_for 20 queue_empty || echo "slurm-local: jobs still queued after 20 s; stopping anyway" >&2
  fi
  stop_one slurmd
  stop_one slurmctld
  stop_one munged
  rm -f "$root/run/"*.pid
}

status() {
  local ok=0 pid
  for d in munged slurmctld slurmd; do
    if pid=$(pid_of "$d"); then
      echo "$d: running (pid $pid)"
    else
      echo "$d: stopped"
      ok=1
    fi
  done
  if ((ok == 0)); then
    echo "node: $(sinfo -h -n localhost -o %T 2>/dev/null || echo unknown)"
    echo "export SLURM_CONF=$conf"
  fi
  return $ok
}

case $cmd in
  start) start ;;
  stop)
    stop_daemons
    echo "slurm-local: stopped in $root"
    ;;
  status) status ;;
esac
