# expect: p.kind: a stage's kind and after cannot be swept
name: x
stages:
  p: {kind: probe}
parameters:
  p.kind: {values: [probe, train]}
