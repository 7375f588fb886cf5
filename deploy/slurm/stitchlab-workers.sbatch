#!/usr/bin/env bash
# stitchlab workers as a Slurm job array: one worker per array task, each leasing jobs from the
# coordinator until it has been idle for STITCHLAB_IDLE_EXIT seconds.
#
#   STITCHLAB_COORDINATOR=login1:7070 STITCHLAB_TOKEN_FILE=~/.stitchlab/worker.token \
#     sbatch --array=0-15 deploy/slurm/stitchlab-workers.sbatch
#
# Before the time limit Slurm sends SIGTERM to this script (--signal=B:TERM@120, "B:" = the
# batch shell, which `exec` below turns into the worker itself): the worker stops leasing, its
# running job writes a checkpoint and is handed back without spending an attempt, and another
# worker resumes it. scancel sends the same SIGTERM first. A worker that is killed outright
# (node failure, SIGKILL) loses its lease after --lease-seconds and the job is retried from its
# last checkpoint. Either way nothing is lost or done twice.
#SBATCH --job-name=stitchlab-worker
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=08:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --output=stitchlab-worker-%A_%a.out
set -euo pipefail

: "${STITCHLAB_COORDINATOR:?set STITCHLAB_COORDINATOR=HOST:PORT of stitchlabd}"
: "${STITCHLAB_TOKEN_FILE:?set STITCHLAB_TOKEN_FILE to a file holding a worker token}"
worker="${STITCHLAB_WORKER:-stitchlab-worker}"
threads="${SLURM_CPUS_PER_TASK:-1}"
# The token travels in the environment, never on a command line that `ps` or `scontrol` shows.
STITCHLAB_TOKEN="$(<"$STITCHLAB_TOKEN_FILE")"
export STITCHLAB_TOKEN

args=(--coordinator "$STITCHLAB_COORDINATOR" --threads "$threads"
      --name "slurm-${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:-0}}-${SLURM_ARRAY_TASK_ID:-0}"
      --idle-exit "${STITCHLAB_IDLE_EXIT:-600}" --log-format "${STITCHLAB_LOG_FORMAT:-text}")
if [[ -n "${STITCHLAB_TLS_CA:-}" ]]; then args+=(--tls-ca "$STITCHLAB_TLS_CA"); fi
if [[ -n "${STITCHLAB_TLS_CERT:-}" ]]; then
  args+=(--tls-cert "$STITCHLAB_TLS_CERT" --tls-key "$STITCHLAB_TLS_KEY")
fi
exec "$worker" "${args[@]}"
