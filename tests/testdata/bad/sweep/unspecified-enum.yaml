# expect: train.model.architecture: unknown Architecture 'unspecified' (valid: eqnet, unet, dit, chi_unet)
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: unspecified}}
