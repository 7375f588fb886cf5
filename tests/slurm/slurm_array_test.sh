#!/usr/bin/env bash
# A real single-node Slurm cluster on loopback (munged, slurmctld, slurmd from Debian's
# slurm-wlm, configuration under a temporary folder) runs deploy/slurm/stitchlab-workers.sbatch
# as a 3-task array against a local stitchlabd. One array task is cancelled (scancel) while its
# worker holds a job; the sweep must still finish with every job succeeded exactly once.
# Everything started here is stopped by process id on exit.
#
# usage: slurm_array_test.sh STITCHLABD STITCHLAB_WORKER STITCHLAB_CLI SBATCH_SCRIPT
# Exit 77 (skipped) where Slurm is not installed or this is not root (slurmd needs root).
set -euo pipefail

daemon="$1" worker="$2" cli="$3" script="$4"
for tool in munged slurmctld slurmd sbatch scancel scontrol sinfo python3; do
  if ! command -v "$tool" > /dev/null; then
    echo "SKIP: $tool not installed (deploy/install-deps.sh installs it)"
    exit 77
  fi
done
if [[ $(id -u) -ne 0 ]]; then
  echo "SKIP: slurmd must run as root"
  exit 77
fi

tmp="$(mktemp -d /tmp/stitchlab-slurm.XXXXXX)"
pids=()
array_job=""
cleanup() {
  set +e
  if [[ -n "$array_job" ]]; then scancel --full "$array_job" 2> /dev/null; sleep 2; fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2> /dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null
  done
  if [[ "${KEEP_SLURM_TMP:-0}" != 1 ]]; then rm -rf "$tmp"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$tmp"/*.log "$tmp"/worker-*.out; do
    [[ -f "$log" ]] && { echo "--- $log"; tail -n 30 "$log"; }
  done
  exit 1
}
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
await() {  # await SECONDS DESCRIPTION COMMAND...
  local seconds="$1" what="$2"
  shift 2
  for _ in $(seq $((seconds * 5))); do
    if "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  fail "timed out after ${seconds}s waiting for $what"
}

# --- munge and Slurm, configured under $tmp ---------------------------------------------------
head -c 1024 /dev/urandom > "$tmp/munge.key"
chmod 400 "$tmp/munge.key"
setsid munged --foreground --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" &
pids+=($!)
await 10 "munged socket" test -S "$tmp/munge.socket"

host="$(hostname -s)"
mkdir -p "$tmp/state" "$tmp/spool"
cat > "$tmp/slurm.conf" << CONF
ClusterName=stitchlabtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge.socket,cred_expire=10
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
EnforcePartLimits=ALL
ReturnToService=2
KillWait=10
MinJobAge=600
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=4 RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
setsid slurmctld -D -f "$SLURM_CONF" > "$tmp/slurmctld.stdout.log" 2>&1 &
pids+=($!)
setsid slurmd -D -f "$SLURM_CONF" > "$tmp/slurmd.stdout.log" 2>&1 &
pids+=($!)
node_idle() { [[ "$(sinfo -h -o %t 2> /dev/null)" == idle ]]; }
await 60 "the node to be idle in sinfo" node_idle

# --- a coordinator on this (login) node and a probe sweep --------------------------------------
printf 'user user-token-slurm\nworker worker-token-slurm\n' > "$tmp/tokens"
printf 'worker-token-slurm\n' > "$tmp/worker.token"
chmod 600 "$tmp/worker.token"
setsid "$daemon" --db "$tmp/stitchlab.db" --tokens "$tmp/tokens" --listen "127.0.0.1:$(free_port)" \
  --lease-seconds 4 --reap-interval-ms 200 > "$tmp/stitchlabd.log" 2>&1 &
pids+=($!)
await 20 "stitchlabd to listen" grep -q "listening on " "$tmp/stitchlabd.log"
address="$(sed -n 's/.*listening on \([^ ]*\).*/\1/p' "$tmp/stitchlabd.log" | head -n 1)"
stitchlab() { "$cli" --coordinator "$address" --token user-token-slurm "$@"; }
cat > "$tmp/sweep.yaml" << 'YAML'
name: slurm-array
stages:
  probe: {kind: probe, sleep_seconds: 6, steps: 12, blob_bytes: 1024}
parameters:
  probe.seed: {values: [1, 2, 3, 4, 5, 6]}
YAML
stitchlab sweep submit "$tmp/sweep.yaml" > "$tmp/submit.log" 2>&1 || fail "submit"

# --- the worker array --------------------------------------------------------------------------
array_job="$(STITCHLAB_COORDINATOR="$address" STITCHLAB_TOKEN_FILE="$tmp/worker.token" \
  STITCHLAB_WORKER="$worker" STITCHLAB_IDLE_EXIT=3 \
  sbatch --parsable --array=0-2 --cpus-per-task=1 --mem=100M --time=10 \
  --output="$tmp/worker-%a.out" --chdir="$tmp" "$script")"
array_job="${array_job%%;*}"
echo "array job $array_job"

# The worker of task 1 holds a job: cancel that task.
task1_busy() {
  stitchlab --format json workers | python3 -c '
import json, sys
name = sys.argv[1]
rows = json.load(sys.stdin)
rows = rows.get("workers", rows) if isinstance(rows, dict) else rows
sys.exit(0 if any(r.get("name") == name and r.get("current_job") for r in rows) else 1)
' "slurm-$array_job-1"
}
await 60 "array task 1 to hold a job" task1_busy
scancel "${array_job}_1"
task1_gone() { scontrol show job "${array_job}_1" | grep -q "JobState=CANCELLED"; }
await 30 "array task 1 to be cancelled" task1_gone

sweep_done() { stitchlab --format json sweep status slurm-array | grep -q '"done": *true'; }
await 180 "the sweep to finish" sweep_done

# --- nothing lost, nothing doubled -------------------------------------------------------------
stitchlab --format json sweep status slurm-array > "$tmp/status.json"
stitchlab --format csv results slurm-array > "$tmp/results.csv"
python3 - "$tmp/status.json" "$tmp/results.csv" << 'PY' || fail "results"
import csv, json, sys
status = json.load(open(sys.argv[1]))
counts = status.get("sweep", status).get("counts", {})
rows = list(csv.DictReader(open(sys.argv[2])))
jobs = {r["job"] for r in rows} if rows and "job" in rows[0] else {r[list(r)[1]] for r in rows}
print("counts:", counts, "result rows:", len(rows), "distinct jobs:", len(jobs))
assert int(counts.get("succeeded", 0)) == 6, counts
assert int(counts.get("failed", 0)) == 0, counts
assert len(rows) == 6 and len(jobs) == 6, rows
PY
grep -q "draining" "$tmp/worker-1.out" || fail "the cancelled worker never drained"
echo "PASS: 6 jobs succeeded once each; array task 1 cancelled mid-job and drained"
