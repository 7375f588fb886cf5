# expect: p.kind: required (collect, train, sample, analyze, probe)
name: x
stages:
  p: {steps: 3}
