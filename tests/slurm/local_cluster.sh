#!/usr/bin/env bash
# scripts/slurm-local.sh: a second start finds the running cluster and keeps it; a
# stale directory (slurmd killed, its pid file left) starts afresh; the daemons listen
# on loopback only; stop cancels a running job and ends every process of the cluster,
# and a second stop is harmless. Exit 77 (skipped) when not run as root.
#   tests/slurm/local_cluster.sh SOURCE_DIR
set -euo pipefail
src=$1
script=$src/scripts/slurm-local.sh
if [ "$(id -u)" != 0 ]; then
  echo "local_cluster.sh: skipped: the one-node SLURM cluster runs as root"
  exit 77
fi
root=$(mktemp -d "${TMPDIR:-/tmp}/aidrive-slurm-local.XXXXXX")
trap '"$script" stop "$root" >/dev/null 2>&1 || true; rm -rf "$root"' EXIT
fail() {
  echo "local_cluster.sh: $*" >&2
  exit 1
}
# Every live process started with this root directory (daemons, job steps, jobs).
ours() {
  local p
  for p in /proc/[0-9]*; do
    if { tr '\0' ' ' <"$p/cmdline"; } 2>/dev/null | grep -qF -- "$root/"; then echo "${p#/proc/}"; fi
  done
}

"$script" start "$root" >/dev/null
pids=$(cat "$root"/run/*.pid | sort)
[ "$(echo "$pids" | wc -l)" = 3 ] || fail "start left $(echo "$pids" | wc -l) pid files, not 3"
again=$("$script" start "$root")
[[ $again == *"already running"* ]] || fail "a second start did not find the cluster: $again"
[ "$(cat "$root"/run/*.pid | sort)" = "$pids" ] || fail "a second start replaced the daemons"

export SLURM_CONF=$root/etc/slurm.conf
for key in SlurmctldPort SlurmdPort; do
  port=$(sed -n "s/^$key=//p" "$SLURM_CONF")
  addrs=$(ss -Htln "( sport = :$port )" | awk '{print $4}')
  [ -n "$addrs" ] || fail "nothing listens on $key $port"
  if echo "$addrs" | grep -qv "^127\.0\.0\.1:"; then fail "$key $port listens on $addrs"; fi
done

kill -KILL "$(cat "$root/run/slurmd.pid")"
for _ in $(seq 50); do "$script" status "$root" >/dev/null || break; sleep 0.1; done
if "$script" status "$root" >/dev/null; then fail "status says running with slurmd killed"; fi
"$script" start "$root" >/dev/null || fail "no start from a stale directory"
"$script" status "$root" >/dev/null || fail "not running after a start from a stale directory"

# A job whose process names the root directory, so that ours() would find it left over.
job=$(sbatch --parsable --output=/dev/null --wrap "exec tail -f $SLURM_CONF")
for _ in $(seq 100); do
  [ "$(squeue -h -j "$job" -o %T)" = RUNNING ] && break
  sleep 0.1
done
[ "$(squeue -h -j "$job" -o %T)" = RUNNING ] || fail "job $job does not run"
"$script" stop "$root" >/dev/null
left=$(ours)
[ -z "$left" ] || fail "processes left after stop: $(for p in $left; do { tr '\0' ' ' <"/proc/$p/cmdline"; } 2>/dev/null; echo; done)"
if "$script" status "$root" >/dev/null; then fail "status says running after stop"; fi
"$script" stop "$root" >/dev/null || fail "a second stop failed"
echo "local_cluster.sh: ok"
