# Noise vs clean-sample prediction: paper Appendix "Does Predicting Noise vs Clean Impact
# Compositionality?" (text, no table). The target does not change composition (novelty); it may
# change sample quality: with the paper's Maze hyperparameters, clean prediction never completed
# the maze for U-Net or Eq-Net, so the paper's navigation runs predict noise and its manipulation
# runs clean (docs/spec.md §4, §6; the released 5×5 runs predicted clean).
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0); Eq-Net 64 ch, 6 hidden blocks,
#   KER 4 (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); continuous
#   time; 10,000 steps, batch 64, lr 1e-3, EMA 0.995, horizon 64 × skip 8; 200 samples, 100 DDPM
#   steps, temperature 0.5; receptive-field and shift-equivariance analyses (16 samples of 50
#   steps).
# Measured (docs/reproduction-ablations.md, "Noise vs clean-sample prediction", seeds 0–2, 10,000 steps):
#   noise / clean completion U-Net 99.8 / 95.2 %, Eq-Net 4.2 / 0.2 %; U-Net novel 0.2 / 0 %.
#   Composition is unchanged, as in the paper; the paper's clean-target failure shows in the
#   Eq-Net only, the clean-target U-Net stays grounded.
# Trials: 2 architectures × 2 targets × 3 training seeds = 12 (1 collect, 12 train, 12 sample,
# 12 analyze jobs; the noise-prediction train jobs are those of arch-compare-maze.yaml).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net {model_dim: 64}; Maze
#   11×11 with 316 demonstrations at horizon 128 × skip 8 (see arch-compare-maze.yaml)
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 500, temperature 0.5, count 1000
name: prediction-target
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
  train.diffusion.prediction: {values: [noise, clean]}
  train.train.seed: {values: [0, 1, 2]}
