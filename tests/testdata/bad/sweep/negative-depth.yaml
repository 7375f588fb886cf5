# expect: train.model.eqnet.depth: must be in [0, 1000], got -3
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: eqnet, eqnet: {depth: -3}}}
