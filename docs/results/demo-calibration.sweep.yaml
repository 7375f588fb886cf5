# sweep demo-calibration, run 2026-12-22 through a coordinator with two one-thread workers
# (submitted as cal.yaml, this text without the header of docs/sweeps/demo-calibration.yaml)
# regenerate: stitchlab sweep submit docs/sweeps/demo-calibration.yaml
name: demo-calibration
stages:
  collect:
    kind: collect
    count: 50
    seed: 0
    task: {kind: maze, maze: {size: 5}}
  train:
    kind: train
    after: collect
    model: {architecture: eqnet}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 5000, batch_size: 64, horizon: 64, skip: 8, learning_rate: 1.0e-3,
            ema_rate: 0.995, checkpoint_every: 1000, seed: 0}
  sample: {kind: sample, after: train, count: 200, steps: 500, temperature: 0.5, seed: 0}
  sample100: {kind: sample, after: train, count: 200, steps: 100, temperature: 0.5, seed: 0}
zip:
  - train.model: [{architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4, fourier_features: 8}},
                  {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4, fourier_features: 8}},
                  {architecture: unet, unet: {model_dim: 16, fourier_features: 8}},
                  {architecture: unet, unet: {model_dim: 16}}]
    train.train.steps: [5000, 7000, 3000, 4000]
