# expect: p.sleep_seconds: max must be >= min
name: x
stages:
  p: {kind: probe}
parameters:
  p.sleep_seconds: {distribution: uniform, min: 2, max: 1}
random: {seed: 0, count: 2}
