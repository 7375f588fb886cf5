# Data scaling vs architecture: paper §4.4, Figures fig:data_scaling (novelty against the number
# of training trajectories), fig:grads (receptive-field gradient maps at 10 and 10,000
# trajectories), fig:total_locality (the `locality_integral` against data scale) and Appendix
# fig:appendix_complete (completion). Every architecture composes once it has enough data, Eq-Net
# with far less (paper: Eq-Net from ≈ 10^1.75 trajectories, DiT ≈ 10^2.75, U-Net ≈ 10^3.75), and
# more data makes every model's receptive field more local; Eq-Net is the most local at every
# size (docs/spec.md §6). The analyze stage gives the receptive field and `locality_integral` at each size.
#
# CPU-scale default: Maze 11×11 (the paper's maze: C(22,11) = 705,432 paths, 1000-step episodes;
#   the 5×5 maze has only 252 paths: from a few hundred demonstrations on, nearly every path is a
#   training path and nothing can be novel), 10 to 10,000 demonstrations
#   (collect seed 0); Eq-Net 64 ch, 6 hidden blocks, KER 2 (kernels 3,3,5,5,7,7,9,9: receptive
#   field 81 of the 128-state plan); U-Net model_dim 16 (×1,2,4,8); continuous time, ε-
#   prediction; 3000 steps, batch 64, lr 1e-3, EMA 0.995, horizon 128 × skip 8 (1017 states cover
#   the episode; the paper's horizon); 200 samples, 50 DDPM steps, temperature 0.5;
#   receptive-field and shift-equivariance analyses.
# Measured (docs/reproduction-data-scaling.md, "Maze 11×11", seed 0 of sizes 10, 100, 300,
#   1000 and 3000): at this default only the U-Net at 10 demonstrations is grounded, and it
#   memorizes; no Eq-Net plan completes. The Eq-Net is the most local at every size
#   (`locality_integral` 8.7-9.0 against 34.2-37.5). data-scaling-maze5.yaml asks the same question where
#   both architectures are grounded at CPU scale.
# Trials: 2 architectures × 7 data sizes × 3 training seeds = 42 (7 collect, 42 train, 42 sample,
# 42 analyze jobs). The paper's figures also have DiT: add
#   - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
# to the zip (63 trials). For a quick 5×5 version: collect.task.maze.size 5, train.train.horizon 64
# and Eq-Net KER 4 (receptive field 49 of 64), sizes up to 300.
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net {model_dim: 64};
#   DiT {d_model: 256, depth: 8, heads: 4}
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 500, temperature 0.5, count 1000 or more; analyze: samples 50 (the default)
name: data-scaling
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 11}}
    count: 316
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 2}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 3000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 128, skip: 8}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 50
    temperature: 0.5
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
zip:
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 2}}
parameters:
  collect.count: {values: [10, 30, 100, 300, 1000, 3000, 10000]}
  train.train.seed: {values: [0, 1, 2]}
