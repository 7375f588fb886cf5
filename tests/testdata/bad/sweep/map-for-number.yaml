# expect: p.steps: expected an integer in [-2147483648, 2147483647], got a map
name: x
stages:
  p: {kind: probe, steps: {a: 1}}
