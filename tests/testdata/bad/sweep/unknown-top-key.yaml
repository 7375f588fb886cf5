# expect: stagez: unknown top-level key (valid: name, stages, parameters, zip, random)
name: x
stagez: {}
stages:
  p: {kind: probe}
