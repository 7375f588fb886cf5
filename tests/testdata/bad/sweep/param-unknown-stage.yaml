# expect: nosuch.steps: no stage named 'nosuch' (stages: p)
name: x
stages:
  p: {kind: probe}
parameters:
  nosuch.steps: {values: [1, 2]}
