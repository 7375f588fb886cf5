# expect: p.steps: set twice
name: x
stages:
  p: {kind: probe, steps: 3, steps: 4}
