# expect: p.steps: values: expected a non-empty list
name: x
stages:
  p: {kind: probe}
parameters:
  p.steps: {values: []}
