# expect: train.train.learning_rate: must be a finite number in [0, 1], got nan
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: eqnet}, train: {steps: 10, learning_rate: .nan}}
