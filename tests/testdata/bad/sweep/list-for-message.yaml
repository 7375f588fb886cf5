# expect: train.model: expected a map of ModelConfig fields, got a sequence
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: [eqnet]}
