# Calibration, continued: the paper's own Eq-Net (no Fourier features) on Maze 5×5, the 128-channel
# network of eqnet-grounding.yaml trained twice as long. There, at 30,000 steps, it completed 85 %
# of its plans with 41 % novel and complete, short of the issue's target (≥ 90 % and ≥ 50 %), and
# both rates were still rising (67.5 % and 33.5 % at 20,000). This file doubles the budget to
# 60,000 steps (the cosine decay spans the whole budget, so its 30,000-step snapshot is not the
# 30,000-step network of eqnet-grounding.yaml), with a snapshot every 10,000 steps sampled from
# 30,000 on. Collect seed 0 and training seed 0 only: the calibration dataset. Run 2026-12-25:
# the snapshot with the most novel-and-complete plans at >= 90 % completion is 50,000 steps
# (97.5 % and 45.5 %, docs/reproduction-fourier.md). It is reported on held-out data:
#   stitchlab sweep submit docs/sweeps/eqnet-grounding-long.yaml --set name=eqnet-grounding-heldout \
#     --set collect.seed=1 --set 'parameters.train.train.seed={values: [0, 1, 2]}' \
#     --set 'parameters.sample.checkpoint_step={values: [50000, 60000]}'
# Cost (fast path, one thread): about 5 steps/s, so about 3.3 hours of one core for the train
# job; a 200-plan, 500-step sample job about two minutes.
name: eqnet-grounding-long
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 128, depth: 6, kernel_expansion_rate: 4}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 60000, batch_size: 64, learning_rate: 1.0e-3, warmup_steps: 1000,
            ema_rate: 0.995, horizon: 64, skip: 8, snapshot_every: 10000}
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
parameters:
  sample.checkpoint_step: {values: [30000, 40000, 50000, 60000]}
  train.train.seed: {values: [0]}
