#!/usr/bin/env bash
# Stops what start-slurm.sh DIR started: cancels the remaining jobs, then TERM (KILL
# after 30 s) to slurmd, slurmctld and, only if start-slurm.sh started it, munged, each
# by the PID in its pid file. Safe to run twice.
set -uo pipefail
DIR="$(cd "$1" 2>/dev/null && pwd)" || exit 0
export SLURM_CONF="$DIR/slurm.conf" PATH="$PATH:/usr/sbin"
alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null; }
stop_pid() {  # name pidfile
  [ -s "$2" ] || return 0
  local pid; pid="$(cat "$2")"
  if alive "$pid"; then
    kill -TERM "$pid"
    for _ in $(seq 1 300); do alive "$pid" || break; sleep 0.1; done
    alive "$pid" && { echo "[stop-slurm] $1 ($pid) still up after 30 s: KILL"; kill -KILL "$pid"; }
    echo "[stop-slurm] $1 stopped (pid $pid)"
  fi
  rm -f "$2"
}
if [ -s "$DIR/run/slurmctld.pid" ] && alive "$(cat "$DIR/run/slurmctld.pid")"; then
  jobs="$(squeue -h -o %A 2>/dev/null | tr '\n' ' ')"
  [ -n "${jobs// /}" ] && scancel $jobs 2>/dev/null
fi
stop_pid slurmd "$DIR/run/slurmd.pid"
stop_pid slurmctld "$DIR/run/slurmctld.pid"
stop_pid munged "$DIR/run/munged.pid"
exit 0
