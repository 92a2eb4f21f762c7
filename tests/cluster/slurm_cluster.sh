#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, from Debian's slurm-wlm and munge,
# for the cluster tests: every daemon runs as root under one scratch folder, on
# ports of its own, and is stopped by `stop`.
#
#   slurm_cluster.sh start DIR   # prints SLURM_CONF=DIR/slurm.conf; exit 3 with the
#                                # reason when the daemons cannot start
#   slurm_cluster.sh stop DIR
set -u
cmd=${1:-}
dir=${2:-}
[[ -n "$cmd" && -n "$dir" ]] || { echo "usage: slurm_cluster.sh start|stop DIR" >&2; exit 2; }

stop() {
  local pids=()
  for p in slurmd slurmctld munged; do
    [[ -f "$dir/$p.pid" ]] && pids+=("$(cat "$dir/$p.pid")")
  done
  if [[ -f "$dir/slurm.conf" ]]; then
    SLURM_CONF="$dir/slurm.conf" scontrol shutdown >/dev/null 2>&1
  fi
  ((${#pids[@]})) && kill "${pids[@]}" 2>/dev/null
  for _ in $(seq 1 40); do  # up to 10 s for them to go, then for good
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.25
  done
  ((${#pids[@]})) && kill -9 "${pids[@]}" 2>/dev/null
  rm -f "$dir"/{slurmd,slurmctld,munged}.pid
  return 0
}

if [[ $cmd == stop ]]; then
  stop
  exit 0
fi

why() { echo "slurm_cluster: cannot start a one-node Slurm: $*" >&2; stop; exit 3; }
for b in munged slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$b" >/dev/null || why "$b is not installed (bash .ci/deps installs slurm-wlm and munge)"
done
[[ $(id -u) -eq 0 ]] || why "the daemons run as root here, and this is uid $(id -u)"

mkdir -p "$dir"/{state,spool,log} || why "cannot make $dir"
# Two free ports, asked of the kernel.
read -r ctl_port d_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
head -c 1024 /dev/urandom >"$dir/munge.key" && chmod 400 "$dir/munge.key"
munged --force --key-file="$dir/munge.key" --socket="$dir/munge.sock" --pid-file="$dir/munged.pid" \
  --log-file="$dir/log/munged.log" --seed-file="$dir/munge.seed" || why "munged failed: $(tail -n 3 "$dir/log/munged.log")"
cat >"$dir/slurm.conf" <<CONF
ClusterName=granulartest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF" || why "slurmctld failed: $(tail -n 5 "$dir/log/slurmctld.log")"
slurmd -f "$SLURM_CONF" || why "slurmd failed: $(tail -n 5 "$dir/log/slurmd.log")"
for _ in $(seq 1 60); do
  sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)' && { echo "SLURM_CONF=$SLURM_CONF"; exit 0; }
  sleep 0.5
done
why "the node did not come up in 30 s: $(sinfo 2>&1 | tail -n 2); $(tail -n 5 "$dir/log/slurmctld.log")"
