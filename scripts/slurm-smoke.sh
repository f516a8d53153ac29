#!/usr/bin/env bash
# A real one-node Slurm cluster on 127.0.0.1 (docs/cluster.md): munged, slurmctld and slurmd
# started as root in a private folder on free ports, then
#   - a 6-run sweep (one run times out: an outcome, not a failure) as a 4-task array with
#     --shard env and its afterany merge job, both from `hapsim sweep --emit-sbatch`;
#   - a 2-shard validate the same way (--plan-only first, then the array, then --merge);
#   - the same sweep's 4 shards under GNU parallel in one shared folder, then --merge;
# each compared with a one-machine `--jobs 2` run: run folders equal but for wall-clock fields,
# validation.json and edges.csv byte for byte. Every array task must end COMPLETED with exit 0.
# Stops every daemon it started by its PID, also on failure. Prints "slurm-smoke: OK ..." and
# exits 0, or says why not and exits 1.
#
# Usage: slurm-smoke.sh HAPSIM_BINARY WORK_DIR
set -euo pipefail

hapsim=$(realpath "$1")
work=$(realpath -m "$2")
src=$(cd "$(dirname "$0")/.." && pwd)
t0=$SECONDS
# seconds to wait for the daemons, and for the jobs of one submission
daemon_wait=30
job_wait=240

fail() {
  echo "slurm-smoke: FAIL: $*" >&2
  exit 1
}

[[ $(id -u) -eq 0 ]] || fail "needs root (slurmd runs jobs as root here); run it as root"
need=(munged mungekey slurmctld slurmd sbatch squeue scontrol parallel python3)
for b in "${need[@]}"; do
  if ! command -v "$b" >/dev/null; then
    echo "slurm-smoke: $b missing, installing with scripts/setup.sh" >&2
    bash "$src/scripts/setup.sh"
    break
  fi
done
for b in "${need[@]}"; do command -v "$b" >/dev/null || fail "$b is not installed"; done

rm -rf "$work"
mkdir -p "$work"
# the daemons' folder: short (a unix socket path is at most 107 bytes) and private
daemons=$(mktemp -d /tmp/hapsim-slurm.XXXXXX)
chmod 755 "$daemons"
mkdir -p "$daemons/state" "$daemons/spool" "$daemons/log"
pids=()

# PIDs of processes other than this shell that hold a file under $daemons open
stray_steps() {
  local d p
  for d in /proc/[0-9]*; do
    p=${d#/proc/}
    [[ $p == "$$" ]] && continue
    ls -l "$d/fd" 2>/dev/null | grep -q -- "-> $daemons/" && echo "$p"
  done
}

cleanup() {
  local rc=$?
  set +e
  if [[ ${#pids[@]} -gt 0 ]]; then
    # jobs first (their steps outlive slurmd otherwise), then the daemons, newest first
    scancel --quiet --user=root >/dev/null 2>&1
    # a job's slurmstepd keeps a socket in the spool folder until it has finished
    for _ in $(seq 50); do
      compgen -G "$daemons/spool/smoke1_*" >/dev/null || break
      sleep 0.2
    done
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[i]}" 2>/dev/null; done
    for _ in $(seq 50); do
      alive=0
      for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
      [[ $alive -eq 0 ]] && break
      sleep 0.2
    done
    for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
    wait 2>/dev/null
    # a job's slurmstepd that outlived slurmd (this script stopped mid-job): the processes that
    # hold a file in the daemons' folder are this cluster's, by PID
    for signal in TERM KILL; do
      for _ in $(seq 25); do
        left=$(stray_steps)
        [[ -z $left ]] && break
        sleep 0.2
      done
      [[ -n $left ]] && kill -"$signal" $left 2>/dev/null
    done
  fi
  if [[ $rc -ne 0 ]]; then
    for f in "$daemons"/log/*.log; do
      [[ -f $f ]] && { echo "--- tail of $f" >&2; tail -n 15 "$f" >&2; }
    done
  fi
  rm -rf "$daemons"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# two free TCP ports on 127.0.0.1
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mungekey --create --keyfile="$daemons/munge.key" --bits=1024 >/dev/null 2>&1 ||
  fail "mungekey could not create a key"
chmod 600 "$daemons/munge.key"
munged --foreground --force --socket="$daemons/munge.sock" --key-file="$daemons/munge.key" \
  --pid-file="$daemons/munged.pid" --log-file="$daemons/log/munged.log" \
  --seed-file="$daemons/munge.seed" >/dev/null 2>&1 &
pids+=($!)

cat >"$daemons/slurm.conf" <<EOF
ClusterName=hapsim-smoke
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$daemons/munge.sock
CredType=cred/munge
StateSaveLocation=$daemons/state
SlurmdSpoolDir=$daemons/spool
SlurmctldPidFile=$daemons/slurmctld.pid
SlurmdPidFile=$daemons/slurmd.pid
SlurmctldLogFile=$daemons/log/slurmctld.log
SlurmdLogFile=$daemons/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=smoke1 NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=smoke Nodes=smoke1 Default=YES MaxTime=10 State=UP
EOF
export SLURM_CONF=$daemons/slurm.conf

for _ in $(seq $((daemon_wait * 5))); do
  [[ -S $daemons/munge.sock ]] && break
  sleep 0.2
done
[[ -S $daemons/munge.sock ]] || fail "munged did not start"
slurmctld -D -c -f "$SLURM_CONF" >"$daemons/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N smoke1 -f "$SLURM_CONF" >"$daemons/log/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq $((daemon_wait * 2))); do
  state=$(sinfo -h -n smoke1 -o %T 2>/dev/null || true)
  [[ $state == idle ]] && break
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || fail "a daemon (pid $p) exited at start"; done
  sleep 0.5
done
[[ $state == idle ]] || fail "node smoke1 not idle after ${daemon_wait}s (state '${state}')"

# submits with submit.sh and waits for both jobs; checks every job ended COMPLETED with exit 0
submit_and_wait() {
  local submit=$1 what=$2 line array merge
  line=$(bash "$submit" --time=5 2>>"$work/submit.log") || fail "$what: submit.sh failed (submit.log)"
  array=$(sed -n 's/^submitted array job \([0-9]*\) .*merge job \([0-9]*\) .*/\1/p' <<<"$line")
  merge=$(sed -n 's/^submitted array job \([0-9]*\) .*merge job \([0-9]*\) .*/\2/p' <<<"$line")
  [[ -n $array && -n $merge ]] || fail "$what: cannot read the job ids from '$line'"
  local waited=0
  while [[ -n $(squeue -h -j "$array,$merge" -o %i 2>/dev/null) ]]; do
    ((waited++ < job_wait)) || fail "$what: jobs $array, $merge still queued after ${job_wait}s"
    sleep 1
  done
  local info states
  info=$(scontrol -o show job "$array" 2>&1; scontrol -o show job "$merge" 2>&1)
  states=$(grep -o 'JobState=[A-Z_]* .*ExitCode=[0-9:]*' <<<"$info" |
    sed 's/JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\)/\1 \2/' | sort | uniq -c | tr -s ' ')
  local tasks
  tasks=$(grep -c "ArrayJobId=$array " <<<"$info" || true)
  grep -q "JobState=COMPLETED.*ExitCode=0:0" <<<"$(grep "^JobId=$merge " <<<"$info")" ||
    fail "$what: merge job $merge did not complete with exit 0 ($states)"
  [[ $(grep "ArrayJobId=$array " <<<"$info" | grep -c "JobState=COMPLETED.*ExitCode=0:0") -eq \
    $3 && $tasks -eq $3 ]] || fail "$what: expected $3 array tasks COMPLETED with exit 0, got:$states"
  echo "slurm-smoke: $what: array job $array ($3 tasks) and merge job $merge COMPLETED, exit 0" >&2
}

# --- the sweep -----------------------------------------------------------------------------------
cd "$work"
cat >flat.lua <<'EOF'
return {
  terrain = { generate = { kind = "flat", size = 12 } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 0 },
  limits = { sim_time_s = 20 },
}
EOF
cat >sweep.lua <<'EOF'
return {
  name = "smoke",
  runs = {
    { scenario = "flat.lua", label = "east", seeds = { 1, 2 } },
    -- 1 s is too short to arrive: an outcome (timeout), which must not fail its array task
    { scenario = "flat.lua", label = "short", set = { ["limits.sim_time_s"] = 1 }, seeds = { 3 } },
  },
  grid = { scenarios = { "flat.lua" }, params = { ["goal.y"] = { 1, -1, 2 } }, seeds = { 5 } },
}
EOF
"$hapsim" sweep sweep.lua --out local --jobs 2 >local.log 2>&1 ||
  fail "the one-machine sweep exited $? (local.log)"
grep -q '"outcome":"timeout"' local/results.jsonl || fail "the short run did not time out"
"$hapsim" sweep sweep.lua --out slurm --jobs 1 --emit-sbatch 4 >/dev/null 2>emit.log ||
  fail "sweep --emit-sbatch exited $?"
submit_and_wait slurm/slurm/submit.sh sweep 4
python3 "$src/scripts/compare_runs.py" local slurm >compare-slurm.log ||
  fail "the Slurm sweep differs from the one-machine sweep: $(head -3 compare-slurm.log)"
[[ ! -e slurm/missing.txt ]] || fail "the merge lists missing runs: $(cat slurm/missing.txt)"

# --- GNU parallel: the same shards, 2 at a time, one shared folder -------------------------------
parallel --will-cite -j2 "$hapsim" sweep sweep.lua --out par --jobs 1 --shard {}/4 \
  ::: 1 2 3 4 >parallel.log 2>&1 || fail "a GNU parallel shard failed (parallel.log)"
"$hapsim" sweep sweep.lua --out par --merge >>parallel.log 2>&1 ||
  fail "the merge after GNU parallel exited $? (parallel.log)"
python3 "$src/scripts/compare_runs.py" local par >compare-par.log ||
  fail "the GNU parallel sweep differs from the one-machine sweep: $(head -3 compare-par.log)"

# --- validate in 2 shards --------------------------------------------------------------------------
cat >validate.lua <<'EOF'
return {
  name = "smoke", seed = 7,
  terrains = {
    { name = "flat", generate = { kind = "flat", size = 10 } },
    { name = "plate50", generate = { kind = "tilt_table", size = 10, angle_deg = 50 } },
  },
  edges = { count = 12, headings = 2, speeds = { 0.5 }, slope_bins_deg = { 0, 5, 60 },
            roughness_bins = { 0, 1 }, margin = 1.5 },
  sense = { from = 2, to = 1, step = 0.5 },
  grid = { slope_max_deg = { 15, 60 }, slope_sum_max = { 2.4, 100 } },
  rigs = false,
  max_false_accept = 0.7,
}
EOF
"$hapsim" validate validate.lua --out vlocal --jobs 2 >vlocal.log 2>&1 ||
  fail "the one-machine validate exited $? (vlocal.log)"
"$hapsim" validate validate.lua --out vslurm --jobs 1 --emit-sbatch 2 >/dev/null 2>>emit.log ||
  fail "validate --emit-sbatch exited $?"
submit_and_wait vslurm/slurm/submit.sh validate 2
cmp -s vlocal/validation.json vslurm/validation.json ||
  fail "validation.json from 2 Slurm shards differs from the one-machine run"
cmp -s vlocal/edges.csv vslurm/edges.csv ||
  fail "edges.csv from 2 Slurm shards differs from the one-machine run"

runs=$(wc -l <local/results.jsonl)
echo "slurm-smoke: OK sweep of $runs runs in 4 array tasks + afterany merge, validate in 2 shards" \
  "+ merge, GNU parallel 4 shards + merge: all equal to one machine ($((SECONDS - t0)) s)"
