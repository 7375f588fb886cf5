# The demo study (`stitchlab demo`, the README's first command): Maze 5×5, Eq-Net vs U-Net, one
# seed, sized to show the paper's contrast in under ten minutes on two cores (its two train jobs
# side by side, one thread each). docs/demo.md compares its scale with the paper's, says how these
# values were chosen (on collect seed 0, over training seeds 0-2) and gives three runs of it
# (seeds 0, 1, 2: `stitchlab demo --set collect.seed=1 --set train.train.seed=1 --set
# sample.seed=1`).
name: demo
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
    train: {steps: 10000, batch_size: 64, horizon: 64, skip: 8, learning_rate: 1.0e-3,
            ema_rate: 0.995, checkpoint_every: 1000, seed: 0}
  # The paper's 500 DDPM steps at its maze temperature.
  sample: {kind: sample, after: train, count: 200, steps: 500, temperature: 0.5, seed: 0}
  analyze: {kind: analyze, after: train, receptive_field: true, shift_equivariance: true,
            samples: 16, steps: 50}
zip:
  # Eq-Net: 64 channels, 6 hidden blocks, kernels 3,3,3,3,5,5,5,5 (input, hidden and output
  # blocks): receptive field 49 of the 64-state plan, the paper's 97/128 ratio; with sin/cos
  # features of its coordinates (k = 1..8), which ground it in thousands of steps instead of the
  # paper's hundreds of thousands and keep it exactly shift-equivariant and local
  # (docs/reproduction-fourier.md, "Fourier state features"). 10,000 steps.
  # U-Net: model_dim 16, ×(1, 2, 4, 8): 1.0 M parameters, the paper's architecture; 6,000 steps
  # ground it, and at its slower rate per step both train jobs end at about the same time.
  - train.model: [{architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                                fourier_features: 8}},
                  {architecture: unet, unet: {model_dim: 16}}]
    train.train.steps: [10000, 6000]
