# The demo study (`stitchlab demo`, the README's first command): Maze 5×5, Eq-Net vs U-Net, one
# seed, sized to finish in about ten minutes on two cores. docs/demo.md compares its scale with
# the paper's and says what it shows; docs/calibration.md records how these values were chosen.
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
    train: {steps: 2500, batch_size: 64, horizon: 64, skip: 8, learning_rate: 4.0e-4,
            ema_rate: 0.995, checkpoint_every: 500, seed: 0}
  sample: {kind: sample, after: train, count: 200, steps: 100, seed: 0}
  analyze: {kind: analyze, after: train, receptive_field: true, shift_equivariance: true,
            samples: 16, steps: 50}
zip:
  # Eq-Net: 64 channels, 6 hidden blocks, kernels 3,3,3,3,5,5,5,5 (input, hidden and output
  # blocks): receptive field 49 of the 64-state plan, the paper's 97/128 ratio.
  # U-Net: model_dim 16, ×(1, 2, 4, 8): 1.0 M parameters.
  - train.model: [{architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}},
                  {architecture: unet, unet: {model_dim: 16}}]
