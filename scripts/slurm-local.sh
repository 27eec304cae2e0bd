#!/usr/bin/env bash
# A single-node Slurm on this machine, for trying and testing `wmsim sweep --slurm`.
#   scripts/slurm-local.sh start    install Debian's slurm-wlm and munge if missing, write a
#                                   slurm.conf for this machine (its CPUs and memory), start
#                                   munged, slurmctld and slurmd; idempotent
#   scripts/slurm-local.sh stop     stop what start started
#   scripts/slurm-local.sh status   say whether it is up
# Everything it writes lives in $WMSIM_SLURM_DIR (default /tmp/wmsim-slurm): the configuration,
# the daemons' state, logs and pid files. Run as root (slurmd runs jobs as their submitter).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
state="${WMSIM_SLURM_DIR:-/tmp/wmsim-slurm}"
conf="$state/slurm.conf"
cmd="${1:-}"

die() { echo "slurm-local: $*" >&2; exit 1; }

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local t="$1" what="$2"; shift 2
  for _ in $(seq 1 $((t * 10))); do
    if "$@" >/dev/null 2>&1; then return 0; fi
    sleep 0.1
  done
  die "$what did not come up within $t s; see the logs in $state/"
}

install_packages() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  [ "$(id -u)" -eq 0 ] || die "installing ${missing[*]} needs root"
  echo "slurm-local: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  # The packages start their services where systemd runs; this script runs its own.
  pkill -x slurmctld 2>/dev/null || true
  pkill -x slurmd 2>/dev/null || true
}

write_conf() {
  local host cpus mem_mb
  host="$(hostname -s)"
  cpus="$(nproc)"
  mem_mb=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
  mkdir -p "$state/ctld" "$state/d" "$state/log"
  chmod 755 "$state"
  cat > "$conf.new" <<CONF
# Written by scripts/slurm-local.sh: one node, this machine.
ClusterName=wmsim-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldPort=${WMSIM_SLURMCTLD_PORT:-6817}
SlurmdPort=${WMSIM_SLURMD_PORT:-6818}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=3600
SlurmdTimeout=60
InactiveLimit=0
KillWait=10
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  if ! cmp -s "$conf.new" "$conf" 2>/dev/null; then mv "$conf.new" "$conf"; else rm -f "$conf.new"; fi
}

start_munge() {
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return 0; fi
  if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null || \
      dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  runuser -u munge -- /usr/sbin/munged --force
  wait_for 10 munged bash -c 'munge -n | unmunge'
  touch "$state/munged.started"  # stop ends only the munged that start started
}

export SLURM_CONF="$conf"

case "$cmd" in
  start)
    install_packages
    write_conf
    start_munge
    if ! pid_alive "$state/slurmctld.pid"; then
      /usr/sbin/slurmctld -f "$conf"
    fi
    wait_for 30 slurmctld scontrol ping
    if ! pid_alive "$state/slurmd.pid"; then
      /usr/sbin/slurmd -f "$conf" -N "$(hostname -s)"  # the node name slurm.conf gives it
    fi
    host="$(hostname -s)"
    node_up() { sinfo -h -n "$host" -o '%T' | grep -Eq '^(idle|mixed|allocated)'; }
    if ! wait_for 30 "slurmd (node $host)" node_up 2>/dev/null; then
      scontrol update nodename="$host" state=resume >/dev/null 2>&1 || true
      wait_for 30 "slurmd (node $host)" node_up
    fi
    echo "slurm-local: up (node $host, $(nproc) CPUs); export SLURM_CONF=$conf to use it"
    ;;
  stop)
    for d in slurmd slurmctld; do
      if pid_alive "$state/$d.pid"; then
        kill "$(cat "$state/$d.pid")"
        for _ in $(seq 1 100); do pid_alive "$state/$d.pid" || break; sleep 0.1; done
      fi
      rm -f "$state/$d.pid"
    done
    if [ -f "$state/munged.started" ]; then
      if [ -f /run/munge/munged.pid ]; then kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true; fi
      rm -f "$state/munged.started"
    fi
    echo "slurm-local: stopped"
    ;;
  status)
    if pid_alive "$state/slurmctld.pid" && pid_alive "$state/slurmd.pid" && scontrol ping >/dev/null 2>&1; then
      echo "slurm-local: up; SLURM_CONF=$conf"
    else
      echo "slurm-local: down"
      exit 1
    fi
    ;;
  *)
    echo "usage: scripts/slurm-local.sh start|stop|status" >&2
    exit 2
    ;;
esac
