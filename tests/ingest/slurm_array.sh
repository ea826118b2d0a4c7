#!/usr/bin/env bash
# Runs a planned partitioned ingest's parts and finish on a real one-node Slurm cluster (docs/scale.md):
#   slurm_array.sh SBATCH_SCRIPT VOXEL DEM OUT PARTS [ingest options, the plan's]
# Starts munged, slurmctld and slurmd on 127.0.0.1 (its own key, socket, config, free ports, state
# and spool in a temp folder; CPUs=2), submits SBATCH_SCRIPT as `sbatch --array=0-(PARTS-1)` and
# the finish with `--dependency=afterok:` on the array (the recipe of docker/slurm/), waits (bounded:
# then scancel and fail) and exits 0 only when every task and the finish completed with status 0.
# Every daemon it started is stopped on any exit; it kills only the PIDs it started.
# Exit 77 (a skip) only when the Slurm or MUNGE binaries are missing.
set -euo pipefail

if (($# < 5)); then
  echo "usage: slurm_array.sh SBATCH_SCRIPT VOXEL DEM OUT PARTS [options]" >&2
  exit 2
fi
sbatch_script=$1 voxel=$2 dem=$3 out=$4 parts=$5
shift 5

# Slurm's daemons live in /usr/sbin, which a test's PATH may lack.
export PATH="$PATH:/usr/sbin:/sbin"
for bin in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  if ! command -v "$bin" >/dev/null; then
    echo "SKIP: $bin not found (Debian's slurm-wlm and munge: bash scripts/deps.sh)"
    exit 77
  fi
done

readonly WAIT_NODE_S=60  # slurmd registers in about a second; a node not idle by then is broken
# The test's parts take seconds each; bounded so that a hang fails (a benchmark's bigger input
# sets VOXEL_SLURM_WAIT_S: bench/scripts/bench_slurm_vs_one.sh).
readonly WAIT_JOBS_S=${VOXEL_SLURM_WAIT_S:-240}
# munged refuses a socket folder without execute permission for all, and a key folder writable by
# anyone but its owner: the folder is made here with known modes, not under the caller's.
dir=$(mktemp -d "${TMPDIR:-/tmp}/voxel_slurm.XXXXXX")
chmod 755 "$dir"
mkdir -m 700 "$dir/munge"
mkdir -m 755 "$dir/run" "$dir/state" "$dir/spool" "$dir/log"
pids=()

dump_logs() {
  for f in "$dir"/log/*; do
    [[ -s $f ]] || continue
    echo "--- $(basename "$f") (last lines)"
    tail -n 20 "$f"
  done
}

cleanup() {
  local rc=$?
  trap - EXIT
  if [[ -S $dir/run/munge.sock && -n ${SLURM_CONF:-} ]]; then
    scancel --quiet --user="$(id -u)" 2>/dev/null || true
    for _ in $(seq 20); do
      [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.5
    done
  fi
  ((rc == 0)) || dump_logs
  # Last started first: slurmd, slurmctld, munged (the daemons need MUNGE to the end).
  for ((i = ${#pids[@]} - 1; i >= 0; --i)); do
    kill "${pids[i]}" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$dir"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 143' TERM INT HUP

fail() {
  echo "FAIL: $*"
  exit 1
}

# Starts a daemon in the foreground of a background job so that its PID is the one to stop.
start() {
  local name=$1
  shift
  "$@" >"$dir/log/$name.out" 2>&1 &
  pids+=($!)
}

wait_for() {
  local what=$1 seconds=$2
  shift 2
  local deadline=$((SECONDS + seconds))
  until "$@"; do
    ((SECONDS < deadline)) || fail "$what not within ${seconds} s"
    for pid in "${pids[@]}"; do
      kill -0 "$pid" 2>/dev/null || fail "a daemon (PID $pid) exited while waiting for $what"
    done
    sleep 0.5
  done
}

mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
start munged munged --foreground --key-file="$dir/munge/munge.key" --socket="$dir/run/munge.sock" \
  --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
wait_for "the MUNGE socket" 20 test -S "$dir/run/munge.sock"

# Two free ports on 127.0.0.1 (bound, read and released; the daemons bind them just after).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)
export SLURM_CONF=$dir/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=voxeltest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/run/munge.sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
# The node is the configured two CPUs even on a machine with fewer (CI runners vary).
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=1024 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
start slurmctld slurmctld -D -c -f "$SLURM_CONF"
start slurmd slurmd -D -f "$SLURM_CONF"
node_idle() { [[ $(sinfo -h -n "$node" -o %T 2>/dev/null) == idle ]]; }
wait_for "node $node idle" "$WAIT_NODE_S" node_idle

# The shipped script as shipped; only its resources are fitted to the test's two-CPU node, one
# CPU a part so that two parts run at once. The finish is the recipe's dependent job.
export VOXEL=$voxel
submitted=$(date +%s.%N)
array=$(sbatch --parsable --array="0-$((parts - 1))" --cpus-per-task=1 --mem=256M \
  --output="$dir/log/part-%a.log" "$sbatch_script" "$dem" "$out" "$parts" "$@")
finish_cmd=$(printf '%q ' "$voxel" ingest "$dem" --out "$out" --parts "$parts" --finish "$@")
finish=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --cpus-per-task=1 \
  --mem=256M --output="$dir/log/finish.log" --wrap "$finish_cmd")
echo "submitted array $array (parts 0-$((parts - 1))) and finish $finish"

# Finished jobs stay in slurmctld's memory for MinJobAge (300 s): their states are read there.
no_jobs() { [[ -z $(squeue -h -o %i) ]]; }
wait_for "the jobs' end" "$WAIT_JOBS_S" no_jobs
# Polled every 0.5 s (wait_for): the figure is up to that late.
echo "slurm: jobs took $(awk -v a="$submitted" -v b="$(date +%s.%N)" 'BEGIN {printf "%.2f", b - a}') s from submission to the finish's end"
scontrol show job -o | tr ' ' '\n' | grep -E '^(JobId|ArrayTaskId|JobState|ExitCode|NodeList)=' |
  paste -s -d ' ' | sed 's/ JobId=/\nJobId=/g'
done_parts=$(grep -c 'JobState=COMPLETED .*ExitCode=0:0' <<<"$(scontrol show job -o "$array")" || true)
((done_parts == parts)) || fail "$done_parts of $parts array tasks completed with status 0"
scontrol show job -o "$finish" | grep -q 'JobState=COMPLETED .*ExitCode=0:0' || fail "the finish job did not complete"
echo "slurm: $parts parts and the finish completed"
