# expect: p.after: 'p' is not an earlier stage (earlier: none)
name: x
stages:
  p: {kind: probe, after: p}
