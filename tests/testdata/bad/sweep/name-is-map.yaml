# expect: name: must be a non-empty string
name: {a: 1}
stages:
  p: {kind: probe}
