# The demo sweep of this build: it exercises the service (queue, leases, heartbeats, checkpoints,
# blobs, metrics, results) with synthetic probe jobs only; it does no science.
name: demo-probe
stages:
  probe:
    kind: probe
    sleep_seconds: 0.3
    steps: 3
    blob_bytes: 4096
parameters:
  probe.seed: {values: [1, 2, 3, 4, 5, 6]}
