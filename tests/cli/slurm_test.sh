#!/usr/bin/env bash
# The bundled fleet (datasets/fleet) on a real single-node Slurm: this script writes a minimal
# slurm.conf in a scratch folder (this host, CPUs=2, every state, spool, log and socket in the
# scratch folder, ports of its own), starts munged, slurmctld and slurmd in the foreground (as
# background jobs whose pids it keeps), waits for the node to be idle, and then
# tests/datasets/fleet_test.py runs scripts/fleet.sh --slurm (maglev batch plan --slurm,
# sbatch --wait of the job array, maglev report --fleet) and checks every array task wrote its
# results and the drifting rig and only it is flagged. A trap always cancels the jobs and stops
# the daemons it started (by pid). Every wait has a timeout.
# Exit 77 (ctest SKIP_RETURN_CODE) with the reason when Slurm or munge is not installed or a
# daemon cannot start; scripts/setup.sh --tests installs slurm-wlm and munge.
# Usage: slurm_test.sh MAGLEV
set -uo pipefail
maglev="$(realpath "$1")"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
skip() { echo "SKIPPED: $*"; exit 77; }

for tool in munged slurmctld slurmd sbatch sinfo scontrol scancel; do
  command -v "$tool" > /dev/null || [ -x "/usr/sbin/$tool" ] ||
    skip "$tool is not installed (Debian slurm-wlm and munge: bash scripts/setup.sh --tests)"
done
PATH="$PATH:/usr/sbin"

dir="$(mktemp -d /tmp/maglev-slurm.XXXXXX)"
chmod 755 "$dir"  # munged wants its socket's folders executable for all
pids=()
cleanup() {
  [ -n "${SLURM_CONF:-}" ] && timeout 10 scancel --quiet --user "$(id -un)" 2> /dev/null
  for ((k = ${#pids[@]} - 1; k >= 0; k--)); do kill "${pids[k]}" 2> /dev/null; done
  for pid in "${pids[@]}"; do  # up to 10 s each to stop, then SIGKILL
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.2; done
    kill -0 "$pid" 2> /dev/null && kill -9 "$pid" 2> /dev/null
  done
  rm -rf "$dir"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
# wait_for SECONDS WHAT COMMAND...: poll COMMAND every 0.2 s; skip naming WHAT and the log on timeout.
wait_for() {
  local seconds="$1" what="$2" log="$3"
  shift 3
  for _ in $(seq $((seconds * 5))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.2; done
  echo "--- $log:"; tail -20 "$log" 2> /dev/null
  skip "$what did not start within $seconds s (log above)"
}
alive() { kill -0 "$1" 2> /dev/null; }

host="$(hostname -s)"
user="$(id -un)"
# Ports of this run (not the default 6817/6818, which a real Slurm on this machine may hold).
base=$((20000 + ($$ % 20000) * 2))

mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 755 "$dir/munge"  # the socket's folder; the key itself is 0600
head -c 1024 /dev/urandom > "$dir/munge/munge.key"
chmod 600 "$dir/munge/munge.key"
munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
  > "$dir/munged.out" 2>&1 &
pids+=($!)
wait_for 10 munged "$dir/munge/munged.log" test -S "$dir/munge/munge.socket"

cat > "$dir/slurm.conf" << CONF
# A single-node Slurm of tests/cli/slurm_test.sh: everything in $dir.
ClusterName=maglevtest
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
# Schedule the next array tasks as soon as a task ends (the default waits up to 3 s).
SchedulerParameters=batch_sched_delay=0
# sbatch --wait polls every 2 s, growing 4-fold (to 32 s) only while below MinJobAge / 3: a
# MinJobAge of 6 s keeps it at 2 s (a completed job stays known to slurmctld for 6 s).
MinJobAge=6
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=maglev Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"

slurmctld -D -c -f "$SLURM_CONF" > "$dir/slurmctld.out" 2>&1 &
pids+=($!)
wait_for 20 slurmctld "$dir/slurmctld.log" scontrol ping
alive "${pids[-1]}" || { tail -20 "$dir/slurmctld.out" "$dir/slurmctld.log"; skip "slurmctld exited"; }
slurmd -D -f "$SLURM_CONF" > "$dir/slurmd.out" 2>&1 &
pids+=($!)
node_idle() { [ "$(sinfo -h -n "$host" -o %T)" = idle ]; }
wait_for 30 "slurmd (node $host idle)" "$dir/slurmd.log" node_idle
echo "single-node Slurm up: $(sinfo -h -o '%P %a %D %T %N %c CPUs')"

# The whole fleet path; timeout signals the test's process group (python, fleet.sh, sbatch).
timeout -k 5 240 /usr/bin/python3 "$root/tests/datasets/fleet_test.py" "$maglev" run slurm
status=$?
[ $status -eq 124 ] && echo "the Slurm fleet did not finish within 240 s" && tail -20 "$dir/slurmctld.log"
exit $status
