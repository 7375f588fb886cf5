# expect: train.model.unet.fourier_features: must be in [0, 256], got 1000
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: unet, unet: {fourier_features: 1000}}}
