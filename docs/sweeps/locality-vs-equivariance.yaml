# Locality vs shift equivariance: paper §4.2, Figure fig:comp_strategies (diversity as more
# samples are drawn, Maze 5×5). Eq-Net (local and shift-equivariant) > Eq-Net+PosEnc (local only:
# the released positional encoding added after the first block, docs/spec.md §3) > U-Net+Aug (shift
# equivariance only, learnt from shift augmentation) > U-Net (neither): both properties help,
# locality more. Released 5×5 runs (800 rollouts, equality rule): distinct / novel paths 104 / 62,
# 80 / 38, 53 / 11, 42 / 0 (docs/spec.md §6). The analyses show the receptive field (locality) and the
# shift-equivariance error of each variant.
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0); Eq-Net 64 ch, 6 hidden blocks,
#   KER 4 (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); continuous
#   time, ε-prediction; 10,000 steps, batch 64, lr 1e-3, EMA 0.995, horizon 64 × skip 8; 200
#   samples, 100 DDPM steps, temperature 0.5; receptive-field and shift-equivariance analyses
#   (16 samples of 50 steps).
# Measured: docs/reproduction-ablations.md, "Locality vs shift equivariance", the table generated from
#   docs/results/locality-vs-equivariance.csv (this file at its default, seeds 0–2).
# Trials: 4 variants × 3 training seeds = 12 (1 collect, 12 train, 12 sample, 12 analyze jobs; the
# Eq-Net and U-Net train jobs are the same jobs as in arch-compare-maze.yaml).
# To compare with the released numbers, also set sample.novelty_rule: equality (a parameter
# `sample.novelty_rule: {values: [subset, equality]}` reports both from the same models).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net entries {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net entries
#   {model_dim: 64}
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 500, temperature 0.5, count 6400 (the memorization curve runs 10 → 6400 rollouts)
name: locality-vs-equivariance
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 64, skip: 8}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 100
    temperature: 0.5
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  # Eq-Net, Eq-Net+PosEnc, U-Net+Aug, U-Net.
  - train.model:
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      positional_encoding: released}}
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: unet, unet: {model_dim: 16}}
    train.train.shift_augmentation: [false, false, true, false]
parameters:
  train.train.seed: {values: [0, 1, 2]}
