#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying `hgsim experiment --slurm` and for the
# end-to-end test (tests/slurm/e2e.sh).
#
#   scripts/slurm-local.sh up     # install slurm-wlm and munge if absent, start the daemons
#   eval "$(scripts/slurm-local.sh env)"   # then sbatch, squeue, sinfo … use this cluster
#   scripts/slurm-local.sh down   # stop exactly the daemons `up` started
#
# Everything lives in the state directory ${HGSIM_SLURM_DIR:-/tmp/hgsim-slurm}: slurm.conf,
# the controller's state, slurmd's spool, logs and PID files. Nothing under /etc is written
# (only the munge key that Debian's package creates is used, or made if it is missing), so the
# Slurm commands find this cluster through SLURM_CONF=$HGSIM_SLURM_DIR/slurm.conf, which `env`
# prints. The daemons are started directly, not by systemd (Debian's image policy keeps
# packages from starting daemons on install, and there may be no systemd): munged as user
# munge, slurmctld and slurmd as root (sudo is used when not root). The node is this host's
# short name at 127.0.0.1 with the CPUs and memory `slurmd -C` finds; proctrack/linuxproc and
# task/none need no cgroups; there is no accounting storage (so `sacct` has nothing to say
# here; squeue and scontrol do). `up` twice is fine: running daemons are left alone.
set -euo pipefail

STATE=${HGSIM_SLURM_DIR:-/tmp/hgsim-slurm}
CONF=$STATE/slurm.conf
TIMEOUT=${HGSIM_SLURM_TIMEOUT:-60}

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "slurm-local: not root and no sudo: the daemons need root" >&2; exit 1
  fi
fi

say() { echo "slurm-local: $*" >&2; }

# Whether the process in PID file $1 is alive.
alive() { [ -s "$1" ] && $SUDO kill -0 "$(cat "$1")" 2>/dev/null; }

install_packages() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null \
    && command -v sbatch >/dev/null; then
    return
  fi
  say "installing slurm-wlm and munge (Debian packages)"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    slurm-wlm munge >/dev/null
}

write_conf() {
  local host node
  host=$(hostname -s)
  # `slurmd -C` prints this node's line, e.g. "NodeName=vm CPUs=2 … RealMemory=24105", then
  # its uptime; keep the line, name the node by the short host name, reach it on loopback.
  node=$(slurmd -C | head -n 1 | sed -E "s/^NodeName=[^ ]+/NodeName=$host/")
  $SUDO mkdir -p "$STATE/state" "$STATE/spool"
  local tmp=$STATE/.slurm.conf.tmp
  cat >"$tmp" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster for hgsim's tests.
ClusterName=hgsim-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SlurmctldPort=${HGSIM_SLURMCTLD_PORT:-6817}
SlurmdPort=${HGSIM_SLURMD_PORT:-6818}
StateSaveLocation=$STATE/state
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
# Keep finished jobs in the controller for 10 minutes, so that a cancelled task can still be
# requeued and scontrol still shows what happened.
MinJobAge=600
SlurmctldDebug=info
SlurmdDebug=info
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  $SUDO mv "$tmp" "$CONF"
}

start_munge() {
  if $SUDO test -S /run/munge/munge.socket.2 && munge -n </dev/null >/dev/null 2>&1; then
    return # a munged already answers (ours from an earlier `up`, or the system's)
  fi
  if ! $SUDO test -s /etc/munge/munge.key; then
    say "creating a munge key"
    $SUDO install -d -o munge -g munge -m 0700 /etc/munge
    $SUDO dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
    $SUDO chown munge:munge /etc/munge/munge.key
    $SUDO chmod 0400 /etc/munge/munge.key
  fi
  $SUDO install -d -o munge -g munge -m 0755 /run/munge
  $SUDO runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid
  local i
  for i in $(seq 50); do
    if $SUDO test -s /run/munge/munged.pid; then break; fi
    sleep 0.1
  done
  # Remember that this munged is ours, so that `down` stops it and nothing else.
  $SUDO cp /run/munge/munged.pid "$STATE/munged.pid"
}

logs() {
  local f
  for f in "$STATE/slurmctld.log" "$STATE/slurmd.log" /var/log/munge/munged.log; do
    if $SUDO test -f "$f"; then echo "---- $f (last lines)" >&2; $SUDO tail -n 25 "$f" >&2; fi
  done
}

up() {
  install_packages
  $SUDO mkdir -p "$STATE"
  if alive "$STATE/slurmctld.pid" || alive "$STATE/slurmd.pid"; then
    say "already running in $STATE (down first to change its configuration)"
  else
    write_conf
  fi
  start_munge
  export SLURM_CONF=$CONF
  if ! alive "$STATE/slurmctld.pid"; then
    $SUDO env SLURM_CONF="$CONF" slurmctld
  fi
  if ! alive "$STATE/slurmd.pid"; then
    $SUDO env SLURM_CONF="$CONF" slurmd
  fi
  local host deadline state=""
  host=$(hostname -s)
  deadline=$((SECONDS + TIMEOUT))
  while [ $SECONDS -lt $deadline ]; do
    state=$(sinfo -h -N -n "$host" -o '%T' 2>/dev/null | head -n 1 || true)
    case "$state" in
      idle|mixed|allocated) say "up: node $host is $state; SLURM_CONF=$CONF"; return 0 ;;
    esac
    sleep 0.5
  done
  say "the node did not become idle within ${TIMEOUT}s (sinfo says: '${state:-nothing}')"
  logs
  exit 1
}

stop_pidfile() {
  local file=$1 name=$2 pid i
  if ! $SUDO test -s "$file"; then return; fi
  pid=$($SUDO cat "$file")
  if $SUDO kill -0 "$pid" 2>/dev/null; then
    $SUDO kill -TERM "$pid" 2>/dev/null || true
    for i in $(seq 100); do
      $SUDO kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    if $SUDO kill -0 "$pid" 2>/dev/null; then
      say "$name ($pid) ignored SIGTERM for 10 s: killing it"
      $SUDO kill -KILL "$pid" 2>/dev/null || true
    fi
    say "stopped $name ($pid)"
  fi
  $SUDO rm -f "$file"
}

down() {
  stop_pidfile "$STATE/slurmd.pid" slurmd
  stop_pidfile "$STATE/slurmctld.pid" slurmctld
  stop_pidfile "$STATE/munged.pid" munged
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  env) echo "export SLURM_CONF=$(printf %q "$CONF")" ;;
  logs) logs ;;
  *) echo "usage: $0 up|down|env|logs   (state in \${HGSIM_SLURM_DIR:-/tmp/hgsim-slurm})" >&2; exit 1 ;;
esac
