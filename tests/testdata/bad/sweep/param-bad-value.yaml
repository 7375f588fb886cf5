# expect: p.steps: must be in [0, 1000000], got -5 (trial 1)
name: x
stages:
  p: {kind: probe}
parameters:
  p.steps: {values: [1, -5]}
