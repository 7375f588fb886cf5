# expect: p.stepz: unknown field 'stepz' of ProbeConfig (valid: sleep_seconds, steps, blob_bytes, fail_attempts, fail_permanently, hang, seed)
name: x
stages:
  p: {kind: probe}
parameters:
  p.stepz: {values: [1, 2]}
