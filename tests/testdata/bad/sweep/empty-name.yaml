# expect: name: must be a non-empty string
name: ''
stages:
  p: {kind: probe}
