#!/bin/sh
# A single-node Slurm cluster on this machine, for the tests labelled slurm: its own munge key and socket,
# slurm.conf, state, spool and logs, all under DIR, on ports of its own, so that it neither needs nor touches a
# system-wide Slurm. Needs root (slurmd runs the jobs as their users). Installs slurm-wlm and munge with apt-get
# when they are missing.
#
#   tests/slurm/cluster.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf; sbatch, squeue, scancel
#   tests/slurm/cluster.sh stop DIR
#
# Ports: SLURM_TEST_PORT (slurmctld) and the next one (slurmd), default 16817.
set -eu
action=${1:?usage: cluster.sh start|stop DIR}
dir=${2:?usage: cluster.sh start|stop DIR}
port=${SLURM_TEST_PORT:-16817}

stop_daemon() {  # pid file, name
  [ -f "$1" ] || return 0
  pid=$(cat "$1")
  if kill "$pid" 2>/dev/null; then
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$1"
}

if [ "$action" = stop ]; then
  [ -d "$dir" ] || exit 0
  SLURM_CONF="$dir/slurm.conf" scancel --full --signal=KILL --user=root >/dev/null 2>&1 || true
  stop_daemon "$dir/run/slurmd.pid"
  stop_daemon "$dir/run/slurmctld.pid"
  stop_daemon "$dir/run/munged.pid"
  echo "cluster: stopped ($dir)"
  exit 0
fi
[ "$action" = start ] || { echo "usage: cluster.sh start|stop DIR" >&2; exit 2; }

if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
  [ "$(id -u)" -eq 0 ] || { echo "cluster: slurm-wlm and munge are missing, and installing them needs root" >&2; exit 1; }
  echo "cluster: installing slurm-wlm and munge"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge >"${dir%/}.apt.log" 2>&1 ||
    { apt-get update -q >/dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
        slurm-wlm munge >"${dir%/}.apt.log" 2>&1; } ||
    { echo "cluster: apt-get failed; see ${dir%/}.apt.log" >&2; exit 1; }
fi
PATH="$PATH:/usr/sbin:/sbin"

"$0" stop "$dir" >/dev/null
rm -rf "$dir"
mkdir -p "$dir/run" "$dir/state" "$dir/spool" "$dir/log"
dir=$(cd "$dir" && pwd)
# munged refuses a key, socket or log that others could write, and a key owned by another user.
chmod 700 "$dir" "$dir/run" "$dir/log"
dd if=/dev/urandom of="$dir/munge.key" bs=1 count=1024 2>/dev/null
chmod 400 "$dir/munge.key"
munged --force --socket="$dir/run/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/run/munged.pid" \
  --log-file="$dir/log/munged.log" --seed-file="$dir/run/munged.seed"

node=$(hostname -s)
cpus=$(nproc)
memory=$(awk '/MemTotal/ { print int($2 / 1024 * 0.8) }' /proc/meminfo)
cat >"$dir/slurm.conf" <<CONF
ClusterName=stribeck-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/run/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# No cgroups in a container: processes are tracked by their parents, tasks are not bound.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# A test waits on the scheduler: start pending jobs and purge ended ones quickly.
SchedulerParameters=sched_interval=2,bf_interval=2
MinJobAge=600
KillWait=10
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -i -f "$SLURM_CONF" -L "$dir/log/slurmctld.log"
slurmd -f "$SLURM_CONF" -L "$dir/log/slurmd.log"
for _ in $(seq 60); do
  if sinfo --noheader --format=%T 2>/dev/null | grep -qx idle; then
    echo "cluster: up, node $node with $cpus CPUs (SLURM_CONF=$SLURM_CONF)"
    exit 0
  fi
  sleep 1
done
echo "cluster: the node did not come up within 60 s; logs in $dir/log:" >&2
tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
exit 1
