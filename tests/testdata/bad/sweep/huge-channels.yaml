# expect: train.model.eqnet.channels: must be in [0, 4096], got 100000000
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: eqnet, eqnet: {channels: 100000000}}}
