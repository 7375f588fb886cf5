# sweep fast-path-chi-unet as submitted, from /work/main/docs/sweeps/fast-path-chi-unet.yaml
# regenerate: stitchlab sweep submit /work/main/docs/sweeps/fast-path-chi-unet.yaml
# Diffusion Policy's Chi U-Net on the fast path (docs/performance.md, "The Chi U-Net on the fast
# path"; since 2026-12-25 its levels time-major on oneDNN, FiLM fused into the GroupNorm + Mish
# pass) against the reference path: the Diffusion Policy planner of replanning.yaml with Fourier
# features exactly as that file trains, samples and analyses it (model_dim 32, widths (1, 2, 4),
# kernel 5, E 64, K = 8; 10,000 steps at lr 1e-3 on windows of 16 states 8 environment steps
# apart; closed loop, replanning every 15 planned states, 100 DDPM steps at temperature 0.5), on
# the demonstrations of collect seed 0, on each path, training seeds 0–2, so that the fast
# path's means can be held against the reference path's seed-to-seed spread by the rule of
# fast-path-equivalence.yaml (`python3 docs/results/equivalence_table.py
# docs/results/fast-path-chi-unet.csv`).
# Trials: 2 paths × 3 training seeds = 6 (1 collect, 6 train, 6 sample, 6 analyze jobs). Cost, one
# thread per job: a reference train job about 8 minutes, a fast one about 4 (the planner bench's
# 22 and 44 steps/s on 2026-12-25), about 40 minutes of one core in all.
name: fast-path-chi-unet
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
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 16, skip: 8}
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
parameters:
  train.model.kernels: {values: [fast, reference]}
  train.train.seed: {values: [0, 1, 2]}
