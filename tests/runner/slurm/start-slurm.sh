#!/usr/bin/env bash
# Starts a private one-node Slurm (slurmctld + slurmd, and munged if none runs) whose
# configuration, state, logs and pid files all live under DIR:
#
#   start-slurm.sh DIR [CTLD_PORT]      then: export SLURM_CONF=DIR/slurm.conf
#
# Needs root (slurmd launches the tasks). Exit 3 if a Slurm or munge binary is missing.
# stop-slurm.sh DIR stops exactly what this started, by PID.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
DIR="$(mkdir -p "$1" && cd "$1" && pwd)"
CTLD_PORT="${2:-$((20000 + $$ % 20000))}"
SLURMD_PORT=$((CTLD_PORT + 1))
NODE=shearlab-node
log() { echo "[start-slurm] $*"; }
die() { echo "[start-slurm] ERROR: $*" >&2; exit 1; }

for b in munge unmunge munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$b" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin" command -v "$b" >/dev/null 2>&1 ||
    { echo "[start-slurm] missing: $b" >&2; exit 3; }
done
export PATH="$PATH:/usr/sbin"
[ "$(id -u)" -eq 0 ] || die "must run as root (slurmd starts tasks as the submitting user)"
mkdir -p "$DIR/state" "$DIR/spool" "$DIR/run" "$DIR/log"

# munge: the authentication every Slurm message carries. Reuse a running munged.
munge_ok() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }
if munge_ok; then
  log "munged already running"
else
  install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge /var/log/munge
  install -d -o munge -g munge -m 0755 /run/munge
  if [ ! -s /etc/munge/munge.key ]; then
    if command -v mungekey >/dev/null; then mungekey --create --keyfile=/etc/munge/munge.key
    else dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none; fi
  fi
  chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
  # munged will not run as root; it daemonizes and writes /run/munge/munged.pid
  runuser -u munge -- munged
  for _ in $(seq 1 50); do munge_ok && break; sleep 0.1; done
  munge_ok || die "munged did not come up (/var/log/munge/munged.log)"
  cp /run/munge/munged.pid "$DIR/run/munged.pid"   # stop-slurm.sh stops only what we started
  log "munged started (pid $(cat "$DIR/run/munged.pid"))"
fi

# slurm.conf, with the node's real memory so that it is not drained for "Low RealMemory"
REALMEM="$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)"
sed -e "s|@DIR@|$DIR|g" -e "s|@CTLD_PORT@|$CTLD_PORT|g" -e "s|@SLURMD_PORT@|$SLURMD_PORT|g" \
    -e "s|@USER@|$(id -un)|g" -e "s|@NODE@|$NODE|g" -e "s|@CPUS@|$(nproc)|g" \
    -e "s|@REALMEM@|${REALMEM:-1000}|g" "$HERE/slurm.conf.in" > "$DIR/slurm.conf"
export SLURM_CONF="$DIR/slurm.conf"

slurmctld -f "$SLURM_CONF"          # daemonizes; pid file under DIR/run
for _ in $(seq 1 100); do scontrol ping 2>/dev/null | grep -q 'is UP' && break; sleep 0.1; done
scontrol ping 2>/dev/null | grep -q 'is UP' || die "slurmctld not responding ($DIR/log/slurmctld.log)"
log "slurmctld up on port $CTLD_PORT (pid $(cat "$DIR/run/slurmctld.pid"))"

slurmd -f "$SLURM_CONF" -N "$NODE"
state=""
for _ in $(seq 1 150); do
  state="$(sinfo -h -n "$NODE" -o %T 2>/dev/null | head -1)"
  case "$state" in idle|mixed|allocated) break ;; esac
  sleep 0.1
done
case "$state" in
  idle|mixed|allocated) log "node $NODE is $state (slurmd pid $(cat "$DIR/run/slurmd.pid"))" ;;
  *) die "node $NODE not ready (state '$state'; $DIR/log/slurmd.log)" ;;
esac
echo "SLURM_CONF=$SLURM_CONF"
