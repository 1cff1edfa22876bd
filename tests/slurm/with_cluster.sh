#!/usr/bin/env bash
# Runs a test program against a one-node SLURM cluster of its own
# (scripts/slurm-local.sh, in a fresh temporary directory), which is stopped and
# removed however the program ends: passing, failing, crashing or timing out.
#   tests/slurm/with_cluster.sh SOURCE_DIR SECONDS PROGRAM [ARGS...]
# SECONDS bounds the program (below ctest's timeout, so that the trap always runs).
# Exit 77 (skipped) when not run as root.
set -euo pipefail
src=$1 seconds=$2
shift 2
# slurmd starts every job as its user, which only root can do: elsewhere the test is
# skipped (ctest's SKIP_RETURN_CODE).
if [ "$(id -u)" != 0 ]; then
  echo "with_cluster.sh: skipped: the one-node SLURM cluster runs as root"
  exit 77
fi
root=$(mktemp -d "${TMPDIR:-/tmp}/aidrive-slurm.XXXXXX")
cleanup() {
  local code=$?
  if ((code != 0)); then
    echo "with_cluster.sh: exit $code; the end of the daemons' logs:" >&2
    tail -n 15 "$root"/log/*.log >&2 2>/dev/null || true
  fi
  "$src/scripts/slurm-local.sh" stop "$root" >/dev/null || true
  rm -rf "$root"
  exit "$code"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
"$src/scripts/slurm-local.sh" start "$root"
export SLURM_CONF=$root/etc/slurm.conf
timeout --signal=TERM --kill-after=10 "$seconds" "$@"
