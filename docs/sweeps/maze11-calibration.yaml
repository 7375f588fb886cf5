# Calibration of the Maze 11×11 headline (paper §4.1, its main maze; issue: Eq-Net ≥ 80 %
# complete with ≥ 50 % novel, U-Net ≤ 5 % novel at ≥ 90 % completion, over 3 seeds): at which
# budget do the planners ground on the paper's maze? At 3,000 steps (data-scaling.yaml,
# docs/reproduction-data-scaling.md) neither completes a plan.
#
# Maze 11×11, 316 demonstrations (the paper's count), collect seed 0: the calibration dataset.
# The Eq-Net is the Fourier variant, not the paper's: 64 channels × 6 hidden blocks at KER 2
# (receptive field 81 of the 128-state plan) with Fourier state features K = 12. On the 11×11
# maze the corridor lines are 2/11 apart in normalised units, so cos(11πx) has the grid's period
# (on Maze 5×5 it is k = 5, inside K = 8); K = 12 covers it. The control is the U-Net with the
# same features (model_dim 16), as in fourier-features.yaml, so that the two differ in
# architecture alone.
# Budget: 30,000 steps of batch 64 at lr 1e-3 with 1,000 warm-up steps, EMA 0.995, horizon 128 ×
# skip 8 (1017 states cover the 1000-step episode), a snapshot every 10,000 steps, each sampled:
# 200 plans of 500 DDPM steps at temperature 0.5. The cosine decay spans the 30,000 steps, so the
# 10,000-step snapshot is not a 10,000-step network.
# Choose, on this seed, the snapshot at which the Eq-Net first meets its target while the U-Net
# completes ≥ 90 %; report on collect seeds 1 and 2 with three training seeds, e.g.
#   stitchlab sweep submit docs/sweeps/maze11-calibration.yaml --set name=maze11-heldout \
#     --set 'parameters.collect.seed={values: [1, 2]}' \
#     --set 'parameters.train.train.seed={values: [0, 1, 2]}' \
#     --set 'parameters.sample.checkpoint_step={values: [STEP]}'
# Trials: 2 networks × 3 snapshots = 6 (1 collect, 2 train, 6 sample, 2 analyze jobs: the analyses
# are of the final, 30,000-step weights).
# Cost estimate (fast path, one thread per job): the 5×5 files' 10,000-step Fourier Eq-Net train
# jobs take 7.6–13.9 minutes at horizon 64 (docs/results/fast-path-equivalence.csv), the Fourier
# U-Net's 9–10.5 (fourier-features-heldout.csv, replanning.csv); at horizon 128 a step costs
# about twice (KER 2's kernels, growing faster, cost more still), so 50–80 minutes per
# 30,000-step train job, and 3–5 minutes per sample job: 2–3 hours of one core.
name: maze11-calibration
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 11}}
    count: 316
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 2,
                                         fourier_features: 12}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 30000, batch_size: 64, learning_rate: 1.0e-3, warmup_steps: 1000,
            ema_rate: 0.995, horizon: 128, skip: 8, snapshot_every: 10000}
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
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 2,
                                      fourier_features: 12}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 12}}
parameters:
  sample.checkpoint_step: {values: [10000, 20000, 30000]}
  train.train.seed: {values: [0]}
