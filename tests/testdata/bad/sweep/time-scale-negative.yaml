# expect: train.diffusion.time_scale: must be a finite number in [0, 1e+06], got -1
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: eqnet}, train: {steps: 5}, diffusion: {time_scale: -1}}
