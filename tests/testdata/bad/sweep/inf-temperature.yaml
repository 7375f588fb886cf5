# expect: sample.temperature: must be a finite number in [0, 100], got inf
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: eqnet}, train: {steps: 10}}
  sample: {kind: sample, after: train, count: 5, temperature: .inf}
