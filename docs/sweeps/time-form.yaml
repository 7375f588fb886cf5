# Continuous vs discrete diffusion time: paper Appendix "Does Using the Continuous or Discrete SDE
# Formulation Impact Compositionality?", Table table:sde_appendix (Eq-Net and U-Net, C and D).
# The form makes no difference to composition: novel Eq-Net 81.5 % (C) / 78.9 % (D), U-Net 0 / 0;
# completion 98.9 / 93.3 % and 100 / 100 % (docs/spec.md §6).
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0); Eq-Net 64 ch, 6 hidden blocks,
#   KER 4 (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); ε-
#   prediction; the discrete form uses T = 100 training levels (diffusion.train_steps default);
#   10,000 steps, batch 64, lr 1e-3, EMA 0.995, horizon 64 × skip 8; 200 samples, 100 DDPM steps
#   (a discrete-form model samples at most T = 100 steps), temperature 0.5; receptive-field and
#   shift-equivariance analyses (16 samples of 50 steps).
# Measured: docs/reproduction-ablations.md, "Continuous vs discrete time", the table generated from
#   docs/results/time-form.csv (this file at its default, seeds 0–2).
# Trials: 2 architectures × 2 forms × 3 training seeds = 12 (1 collect, 12 train, 12 sample,
# 12 analyze jobs; the continuous-form train jobs are those of arch-compare-maze.yaml).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net {model_dim: 64}; Maze
#   11×11 with 316 demonstrations at horizon 128 × skip 8 (see arch-compare-maze.yaml)
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: temperature 0.5, count 1000, steps 100 (the most a discrete model with T = 100 takes;
#   the continuous runs may use 500, the paper's navigation setting)
name: time-form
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
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
parameters:
  train.diffusion.form: {values: [continuous, discrete]}
  train.train.seed: {values: [0, 1, 2]}
