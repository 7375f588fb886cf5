# expect: zip: expected a list of maps of <stage>.<field path> to a list
name: x
stages:
  p: {kind: probe}
zip: {p.steps: [1, 2]}
