#!/usr/bin/env bash
# The stitchlab coordinator as a long-running Slurm job (for clusters where login nodes must not
# run services). It writes HOST:PORT to $STITCHLAB_STATE/coordinator.address once listening, so
# that worker arrays can be pointed at it:
#
#   STITCHLAB_STATE=/shared/stitchlab sbatch deploy/slurm/stitchlab-coordinator.sbatch
#   STITCHLAB_COORDINATOR=$(cat /shared/stitchlab/coordinator.address) \
#     STITCHLAB_TOKEN_FILE=/shared/stitchlab/worker.token sbatch deploy/slurm/stitchlab-workers.sbatch
#
# The database must live on a local or POSIX-locking file system (SQLite); put it on the node's
# disk and back it up, or keep the coordinator on a fixed service node (see README.md here).
# SIGTERM (scancel, or the time limit) shuts it down cleanly; workers wait with backoff and
# carry on when it is restarted on the same file.
#SBATCH --job-name=stitchlab-coordinator
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=7-00:00:00
#SBATCH --signal=B:TERM@60
#SBATCH --output=stitchlab-coordinator-%j.out
set -euo pipefail

: "${STITCHLAB_STATE:?set STITCHLAB_STATE to a folder for the database, tokens and address}"
port="${STITCHLAB_PORT:-7070}"
daemon="${STITCHLAB_D:-stitchlabd}"
args=(--db "$STITCHLAB_STATE/stitchlab.db" --tokens "$STITCHLAB_STATE/tokens"
      --listen "0.0.0.0:$port" --allow-remote --lease-seconds "${STITCHLAB_LEASE_SECONDS:-60}"
      --log-format "${STITCHLAB_LOG_FORMAT:-text}")
if [[ -n "${STITCHLAB_METRICS_PORT:-}" ]]; then
  args+=(--metrics-listen "0.0.0.0:$STITCHLAB_METRICS_PORT")
fi
if [[ -f "$STITCHLAB_STATE/server.crt" ]]; then
  args+=(--tls-cert "$STITCHLAB_STATE/server.crt" --tls-key "$STITCHLAB_STATE/server.key")
fi
echo "$(hostname -f):$port" > "$STITCHLAB_STATE/coordinator.address"
exec "$daemon" "${args[@]}"
