# expect: random.seed: expected a non-negative integer, got '-1'
name: x
stages:
  p: {kind: probe}
parameters:
  p.sleep_seconds: {distribution: uniform, min: 0, max: 1}
random: {seed: -1, count: 2}
