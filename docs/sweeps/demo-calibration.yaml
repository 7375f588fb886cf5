# How the demo's settings were chosen (docs/demo.md, "How its settings were chosen"): on collect
# seed 0 and training seed 0 only, the Fourier Eq-Net at 5,000 and 7,000 steps and the U-Net with
# and without Fourier features at 3,000 and 4,000 steps, each sampled with 100 and with 500 DDPM
# steps. The demo took the cheapest pair that shows the contrast: the Eq-Net at 7,000 steps and
# the plain U-Net at 4,000, sampled with 500. Results: docs/results/demo-calibration.csv.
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
