# Training budget of the Eq-Net with Fourier state features (beyond the paper;
# docs/reproduction-fourier.md, "Training budget").
# At 10,000 steps (fourier-features.yaml) the Eq-Net + Fourier K = 8 composes (43.7 % novel and
# complete over three seeds at 500 DDPM steps) but stays short of the issue's target of 50 % with
# completion of at least 90 %: a fifth of its plans still die cutting a corner into a block, and
# its training loss is still falling when the cosine schedule ends. This file trains the same
# model for 10,000 and 20,000 steps (the schedule stretches with the steps), everything else as
# in fourier-features.yaml, so the 10,000-step trials are that file's jobs.
# Measured: at 20,000 steps 94 % of the plans complete and 62 % are novel and complete (three
# seeds), the issue's target. A 20,000-step train job took 71 minutes on one core (4.7 steps/s
# beside another job), a 500-step sample job about 3; the three new trials run in about 2.5 hours
# on two workers of one thread each.
# Trials: 2 budgets × 3 training seeds = 6 (3 shared with fourier-features.yaml).
#
# Paper scale: 500,000 steps of batch 256 (arch-compare-maze.yaml's header), 100 times the
# samples of the 20,000-step trials.
name: training-steps
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                         fourier_features: 8}}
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
parameters:
  train.train.steps: {values: [10000, 20000]}
  train.train.seed: {values: [0, 1, 2]}
