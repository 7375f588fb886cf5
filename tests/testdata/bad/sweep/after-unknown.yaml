# expect: p.after: 'q' is not an earlier stage (earlier: none)
name: x
stages:
  p: {kind: probe, after: q}
