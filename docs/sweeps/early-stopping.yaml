# Early stopping (the paper's appendix "Does overfitting impact compositionality?", Figure
# "overfitting"): novelty, completion and novel-and-complete against training steps, for the
# demo's two models, from snapshots of one train job per model and seed (docs/reproduction-fourier.md,
# "Early stopping").
# Each train job runs 10,000 steps (the demo's Eq-Net budget; the demo's U-Net memorizes by
# 6,000) and keeps its checkpoint every 500 steps (train.snapshot_every); a sample job per
# point reads the snapshot of its step (sample.checkpoint_step). A snapshot early in a run is
# not the end of a shorter run: its learning rate has not decayed yet, as in early stopping.
# Everything else is the demo's (docs/sweeps/demo.yaml): Maze 5×5, 50 demonstrations, Eq-Net
# 64 ch with Fourier K = 8, U-Net model_dim 16; batch 64 at lr 1e-3, EMA 0.995; 200 plans of 500
# DDPM steps at temperature 0.5. Those settings were chosen on collect seed 0; this file reports
# on collect seed 1.
# Trials: 2 models × 5 steps × 3 training seeds = 30 sample jobs on 6 train jobs; about 100
# minutes of one core in all (a train job 8-10 minutes, a sample job 1-2).
name: early-stopping
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 1
  train:
    kind: train
    after: collect
    model: {architecture: eqnet}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 64, skip: 8, snapshot_every: 500}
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
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16}}
parameters:
  sample.checkpoint_step: {values: [500, 1000, 2500, 5000, 10000]}
  train.train.seed: {values: [0, 1, 2]}
