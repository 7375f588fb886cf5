# expect: p.steps: set twice in parameters or zip
name: x
stages:
  p: {kind: probe}
parameters:
  p.steps: {values: [1, 2]}
zip:
  - p.steps: [1, 2]
