# Data scaling on Maze 5×5, where both architectures are grounded at CPU scale (beyond the
# paper; docs/reproduction-data-scaling.md, "Maze 5×5"). data-scaling.yaml runs the
# paper's maze, 11×11, where at 3,000 steps no Eq-Net plan completes and the curve cannot be read.
# Here the models are the 5×5 comparison's: the U-Net of arch-compare-maze.yaml and the Eq-Net
# with Fourier state features of fourier-features.yaml, 10,000 steps each: at 50 demonstrations
# the train jobs are those files' seed-0 ones, and the Eq-Net's sample job fourier-features'.
#
# The 5×5 maze has C(10,5) = 252 monotone paths. Novelty saturates as the demonstrations cover
# them: the paper's caption notes the same of its 11×11 maze at 10,000 trajectories. The sizes
# stop at 300, where about three quarters of the paths are training paths.
#
# Measured (docs/reproduction-data-scaling.md, "Maze 5×5", seed 0): novel and complete, Eq-Net
#   11 / 51 / 48 / 46.5 / 23.5 % at 10 / 30 / 50 / 100 / 300 demonstrations, U-Net 0 / 0 / 0 / 1 /
#   8.5 %; `locality_integral` U-Net 15.0 → 10.9, Eq-Net 6.9–8.5. Ten train jobs of 12–27 minutes:
#   about 90 minutes on two workers of one thread each.
# Trials: 2 architectures × 5 data sizes × 1 training seed = 10 (5 collect, 10 train, 10 sample,
# 10 analyze jobs). Add seeds under `parameters` (train.train.seed: {values: [0, 1, 2]}) for
# intervals. The Eq-Net trains first: it is the slowest per step.
#
# Paper scale: data-scaling.yaml's header.
name: data-scaling-maze5
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                         fourier_features: 8}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 64, skip: 8}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 500
    temperature: 0.5
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
    train.priority: [0, 10]
parameters:
  collect.count: {values: [10, 30, 50, 100, 300]}
  train.train.seed: {values: [0]}
