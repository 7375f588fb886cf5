# sweep fourier-dit-control as submitted, from docs/sweeps/fourier-dit-control.yaml
# regenerate: stitchlab sweep submit docs/sweeps/fourier-dit-control.yaml
# A control for the Fourier state features (docs/reproduction-fourier.md, "Robustness"): the DiT
# of arch-compare-maze.yaml (d_model 64, depth 4, 4 heads), which has neither local receptive
# fields nor shift equivariance, without and with the K = 8 features of the Eq-Net
# (model.dit.fourier_features: sin(πkx), cos(πkx), k = 1..8, of each coordinate beside it, on
# every token). If the features alone made plans compose, the DiT + Fourier should compose
# too; if composition needs the Eq-Net's architecture, it should stay where the plain DiT is.
# On the held-out dataset of fourier-robustness.yaml (collect seed 1, same settings, training
# seeds 0–2), so the two tables sit side by side. The plain DiT's train jobs are
# arch-compare-maze-heldout's on this dataset, spec for spec (a coordinator that ran it reuses
# them); its samples here take this file's 500 DDPM steps.
# Trials: 2 models × 3 training seeds = 6 (1 collect, 6 train, 6 sample, 6 analyze jobs). Cost,
# one thread per job on the fast path: a 10,000-step DiT train job about 15 minutes, a
# 500-step sample job under a minute; about 1.5 hours of one core with every train job new.
name: fourier-dit-control
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 1
  train:
    kind: train
    after: collect
    model: {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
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
      - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
      - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4, fourier_features: 8}}
parameters:
  train.train.seed: {values: [0, 1, 2]}
