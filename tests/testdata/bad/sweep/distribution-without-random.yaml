# expect: p.sleep_seconds: a distribution needs a top-level `random: {seed: N}`
name: x
stages:
  p: {kind: probe}
parameters:
  p.sleep_seconds: {distribution: uniform, min: 0, max: 1}
