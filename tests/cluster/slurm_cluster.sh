#!/bin/bash
# A one-node Slurm cluster on localhost for the tests and benchmarks: munged, slurmctld and
# slurmd with a config generated into a folder of their own, on free ports, run as root.
#
#   slurm_cluster.sh start DIR      start it; DIR/env then exports SLURM_CONF for clients
#   slurm_cluster.sh stop DIR       cancel its jobs and stop the three daemons
#   slurm_cluster.sh run DIR CMD... start, run CMD with SLURM_CONF exported, stop (always);
#                                   exits with CMD's exit code. DIR "-": a fresh folder under
#                                   /tmp, removed afterwards unless CMD failed
#
# DIR must be short (munge's socket path has to fit in 107 bytes) and is created if missing.
# A missing program or a daemon that does not come up is an error (exit 1), never a skip: a
# test that needs the cluster fails without one.
#
# What makes Slurm run as root in a container without systemd or cgroups: SlurmUser=root,
# ProctrackType=proctrack/linuxproc, TaskPlugin=task/none, JobAcctGatherType=jobacct_gather/none,
# a private munged (its socket directory at mode 0755) named by AuthInfo=socket=, and the node
# named as `hostname -s` says.
set -u

die() {
  echo "slurm_cluster: $*" >&2
  exit 1
}

need_programs() {
  local program
  # The daemons run as root here (SlurmUser=root), which needs no slurm account or sudo setup.
  [ "$(id -u)" = 0 ] || die "the one-node cluster runs its daemons as root; run the test as root"
  for program in munged mungekey slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
    command -v "$program" >/dev/null 2>&1 ||
      PATH="$PATH:/usr/sbin:/sbin" command -v "$program" >/dev/null 2>&1 ||
      die "$program is not installed (Debian packages slurm-wlm and munge; .ci/install-deps)"
  done
}

# Ports the kernel reports free now; Slurm binds them a moment later, which is as good as a
# test on a shared machine can do without a port broker.
free_ports() {
  python3 - "$1" <<'EOF'
import socket, sys
sockets = []
for _ in range(int(sys.argv[1])):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    sockets.append(s)
print(" ".join(str(s.getsockname()[1]) for s in sockets))
EOF
}

pid_of() { [ -s "$1" ] && cat "$1"; }

# Stops a daemon we started, by the pid it wrote, and waits until it is gone.
stop_pid_file() {
  local pid
  pid=$(pid_of "$1") || return 0
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -9 "$pid" 2>/dev/null
}

start_cluster() {
  local dir=$1
  need_programs
  export PATH="$PATH:/usr/sbin:/sbin"
  mkdir -p "$dir" || die "cannot create $dir"
  dir=$(cd "$dir" && pwd)
  local socket="$dir/munge/munge.socket.2"
  [ ${#socket} -lt 107 ] || die "$dir is too long for munge's socket path (${#socket} bytes, 107 at most)"
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" || die "cannot create folders in $dir"
  chmod 0755 "$dir" "$dir/munge"

  rm -f "$dir/munge/munge.key"
  mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 ||
    die "mungekey could not create $dir/munge/munge.key"
  chmod 0400 "$dir/munge/munge.key"
  munged --force --socket="$socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" ||
    die "munged did not start (see $dir/log/munged.log)"

  local host cpus memory ports
  host=$(hostname -s)
  cpus=${A3D_SLURM_CPUS:-$(nproc)}
  memory=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
  ports=($(free_ports 2)) || die "no free ports"
  cat >"$dir/slurm.conf" <<EOF
ClusterName=a3dtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/slurmd-%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
SlurmdParameters=config_overrides
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
MaxArraySize=10001
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=a3d Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  echo "export SLURM_CONF='$dir/slurm.conf'" >"$dir/env"
  export SLURM_CONF="$dir/slurm.conf"

  slurmctld -c -f "$SLURM_CONF" || die "slurmctld did not start (see $dir/log/slurmctld.log)"
  slurmd -f "$SLURM_CONF" || die "slurmd did not start (see $dir/log/slurmd.log)"

  # Up when the node is idle in the partition (a node left down by a crash comes back with
  # ReturnToService=2).
  local state=""
  for _ in $(seq 300); do
    state=$(sinfo -h -n "$host" -o %t 2>/dev/null | head -n 1)
    [ "$state" = idle ] && break
    sleep 0.1
  done
  if [ "$state" != idle ]; then
    tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2
    stop_cluster "$dir"
    die "the node did not come up (state '$state'; logs in $dir/log)"
  fi
  echo "slurm_cluster: up in $dir (node $host, $cpus CPUs, ports ${ports[*]})" >&2
}

stop_cluster() {
  local dir=$1
  [ -d "$dir" ] || return 0
  dir=$(cd "$dir" && pwd)
  export PATH="$PATH:/usr/sbin:/sbin"
  if [ -s "$dir/slurmctld.pid" ]; then
    export SLURM_CONF="$dir/slurm.conf"
    # Jobs first, so no step outlives the daemons.
    scancel --full --quiet --user=root 2>/dev/null
    for _ in $(seq 100); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  stop_pid_file "$dir/slurmd.pid"
  stop_pid_file "$dir/slurmctld.pid"
  stop_pid_file "$dir/munge/munged.pid"
}

[ $# -ge 2 ] || die "usage: slurm_cluster.sh start|stop DIR, or slurm_cluster.sh run DIR COMMAND..."
action=$1
dir=$2
shift 2
case "$action" in
start) start_cluster "$dir" ;;
stop) stop_cluster "$dir" ;;
run)
  [ $# -ge 1 ] || die "run needs a command"
  need_programs
  fresh=false
  if [ "$dir" = - ]; then
    dir=$(mktemp -d /tmp/a3d-slurm.XXXXXX) || die "cannot create a folder under /tmp"
    fresh=true
  fi
  status=1
  trap 'stop_cluster "$dir"; if $fresh && [ "$status" = 0 ]; then rm -rf "$dir"; fi' EXIT
  trap 'exit 130' INT TERM
  start_cluster "$dir"
  "$@"
  status=$?
  [ "$status" = 0 ] || echo "slurm_cluster: the command exited with $status; the cluster's logs are in $dir/log" >&2
  exit $status
  ;;
*) die "unknown action '$action' (start, stop or run)" ;;
esac
