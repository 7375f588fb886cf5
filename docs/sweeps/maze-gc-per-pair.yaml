# Maze-GC counted the paper's way, on a held-out dataset (docs/reproduction.md, "Maze-GC"): the
# paper's "unique paths" (Table gc_results: Eq-Net 116.8, U-Net 0) are the distinct successful
# paths among each evaluation pair's own 500 rollouts, averaged over the pairs. This file samples
# 500 plans for every evaluation pair (sample.rollouts_per_pair) and reports that count as
# unique_successful_paths_per_pair, beside unique_successful_outcomes over all pairs.
# The network is maze-gc.yaml's Eq-Net with Fourier state features, the one that is grounded at
# this scale (58.0 % success on collect seed 0); everything else is maze-gc.yaml's: Maze-GC 5×5,
# the released dataset's recipe (280 walks), 10,000 steps of batch 64 at lr 1e-3, EMA 0.995,
# horizon 64 × skip 8, 500 DDPM steps at temperature 0.5. Those settings were chosen on collect
# seed 0; this file reports on collect seed 1, whose evaluation pairs differ.
# Receptive-field and shift-equivariance analyses as in maze-gc.yaml.
# Trials: 3 training seeds; a sample job is about 6,000 plans, 11 minutes of one core at
# 9 plans/s; about 20 minutes per trial.
name: maze-gc-per-pair
stages:
  collect:
    kind: collect
    task: {kind: maze_gc, maze: {size: 5}}
    count: 50
    seed: 1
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
    rollouts_per_pair: 500
    steps: 500
    temperature: 0.5
    goal_conditioned: true
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
parameters:
  train.train.seed: {values: [0, 1, 2]}
