# A seconds-long study for the end-to-end tests: the demo's pipeline at toy sizes.
name: tiny-study
stages:
  collect: {kind: collect, count: 12, seed: 0, task: {kind: maze, maze: {size: 5}}}
  train:
    kind: train
    after: collect
    model: {architecture: eqnet}
    diffusion: {prediction: clean}
    train: {steps: 60, batch_size: 16, horizon: 64, skip: 8, learning_rate: 1.0e-3,
            ema_rate: 0.9, checkpoint_every: 20}
  sample: {kind: sample, after: train, count: 20, steps: 10}
  analyze: {kind: analyze, after: train, receptive_field: true, shift_equivariance: true,
            samples: 4, steps: 10}
zip:
  - train.model: [{architecture: eqnet, eqnet: {channels: 16, depth: 2, kernel_expansion_rate: 1}},
                  {architecture: unet, unet: {model_dim: 8, dim_mults: [1, 2]}}]
