# The DiT of the fast path (docs/fast-path.md, "The DiT on the fast path"; since 2026-12-25 its
# linear layers on oneDNN's sgemm, attention one node) against the reference path: the DiT of
# arch-compare-maze.yaml exactly as that file trains, samples and analyses it (d_model 64, depth
# 4, 4 heads; 10,000 steps at lr 1e-3; 100 DDPM steps at temperature 0.5), on the same
# demonstrations (collect seed 0), on each path, training seeds 0–2, so that the fast path's
# means can be held against the reference path's seed-to-seed spread by the rule of
# fast-path-equivalence.yaml (`python3 docs/results/equivalence_table.py
# docs/results/fast-path-dit.csv`).
# Trials: 2 paths × 3 training seeds = 6 (1 collect, 6 train, 6 sample, 6 analyze jobs). Cost, one
# thread per job: a reference train job about 33 minutes, a fast one about 15 (the planner bench's
# 5.3 and 11.6 steps/s on 2026-12-25), about 2.5 hours of one core in all.
name: fast-path-dit
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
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
  train.model.kernels: {values: [fast, reference]}
  train.train.seed: {values: [0, 1, 2]}
