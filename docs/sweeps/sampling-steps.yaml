# Denoising steps at sampling time: paper Appendix "Does the Number of Diffusion Sampling Steps
# Impact Compositionality?", Table table:sampling_steps (1000 samples per model). More steps raise
# completion (Eq-Net 10.5 / 80.7 / 92.7 / 98.9 / 99.2 % at 10 / 50 / 100 / 500 / 1000 steps) while
# novelty stays flat at ≈ 80 % from about 50 steps (docs/spec.md §6). Continuous time, so any step count is
# valid on a model trained once.
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0); Eq-Net 64 ch, 6 hidden blocks,
#   KER 4 (receptive field 49 of the 64-state plan); continuous time, ε-prediction; 10,000 steps,
#   batch 64, lr 1e-3, EMA 0.995, horizon 64 × skip 8; 200 samples, temperature 0.5, DDPM steps
#   10, 20, 50, 100, 200, 500, 1000; receptive-field and shift-equivariance analyses (16 samples
#   of 50 steps).
# Measured (docs/reproduction-ablations.md, "Sampling steps", seeds 0–2, 10,000 steps): Eq-Net completion
#   0 / 2.8 / 3.7 / 4.2 / 4.0 / 5.5 / 6.0 % at 10 / 20 / 50 / 100 / 200 / 500 / 1000 steps. As in
#   the paper it rises with the steps, mostly before 100, but at this training budget from 0 to
#   6 %, where the paper's rises from 10 to 99 %.
# Trials: 7 step counts × 3 training seeds = 21, but only the sample stage varies: the trials of a
# seed share one collect, train and analyze job (identical specs are one job), so this is
# 1 collect, 3 train, 21 sample and 3 analyze jobs; the train jobs are also those of the Eq-Net
# trials of arch-compare-maze.yaml.
# The paper's table also has U-Net and DiT: add their entries as a zip on train.model (copy the
# zip of arch-compare-maze.yaml), 63 trials.
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   train.model.eqnet {channels: 256, depth: 15, kernel_expansion_rate: 10}; Maze 11×11 with 316
#   demonstrations at horizon 128 × skip 8 (see arch-compare-maze.yaml)
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: temperature 0.5, count 1000; the table's step counts are 10, 50, 100, 500, 1000
name: sampling-steps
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
parameters:
  train.train.seed: {values: [0, 1, 2]}
  sample.steps: {values: [10, 20, 50, 100, 200, 500, 1000]}
