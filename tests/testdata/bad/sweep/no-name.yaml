# expect: name: required
stages:
  p: {kind: probe}
