# expect: p.kind: unknown stage kind 'teleport' (valid: collect, train, sample, analyze, probe)
name: x
stages:
  p: {kind: teleport}
