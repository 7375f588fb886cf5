# sweep replanning-calibration as submitted, from docs/sweeps/replanning-calibration.yaml
# regenerate: stitchlab sweep submit docs/sweeps/replanning-calibration.yaml
# Calibration of Diffusion Policy on collect seed 0 (the calibration dataset; replanning.yaml
# reports on collect seed 1). At replanning.yaml's 10,000 steps its Chi U-Net with Fourier
# features completes 6.5 % of its plans: its agents die where a new plan takes over. This file
# tries the budget (30,000 steps, sampled from snapshots at 10,000, 20,000 and 30,000), the
# width (model_dim 32 and 64) and the execution horizon (the paper's Ta 15, and 8: replanning
# twice as often), training seed 0; everything else is replanning.yaml's Diffusion Policy + Fourier.
# Cost: a 30,000-step train job of the 32-wide network takes about 25 minutes of one core, of the
# 64-wide one about 4 times that; the 12 sample jobs about a minute each.
name: replanning-calibration
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: chi_unet, time_embedding_dim: 64,
            chi_unet: {model_dim: 32, dim_mults: [1, 2, 4], kernel_size: 5, fourier_features: 8}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 30000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 16, skip: 8, snapshot_every: 10000, seed: 0}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 100
    temperature: 0.5
    execution_horizon: 15
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
    executed_states: 64  # the 500-step episode at skip 8: the field over the executed plan too
parameters:
  train.model.chi_unet.model_dim: {values: [32, 64]}
  sample.checkpoint_step: {values: [10000, 20000, 30000]}
  sample.execution_horizon: {values: [15, 8]}
