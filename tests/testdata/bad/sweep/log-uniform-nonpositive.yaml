# expect: p.sleep_seconds: min: must be > 0 for log_uniform
name: x
stages:
  p: {kind: probe}
parameters:
  p.sleep_seconds: {distribution: log_uniform, min: 0, max: 1}
random: {seed: 0, count: 2}
