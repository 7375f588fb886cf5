# expect: p: expected a map with kind and the stage's fields, got a scalar
name: x
stages:
  p: probe
