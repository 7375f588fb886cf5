# The time-major U-Net of the fast path (docs/fast-path.md, "The fast path"; since 2026-12-25
# every convolution a oneDNN primitive) against the reference path's U-Net rows of
# fast-path-equivalence.yaml: the demo's U-Net exactly as that file trains, samples and
# analyses it, on the same demonstrations (collect seed 0) with the same training seeds 0–2, on
# the fast path in float32 and under BF16 compute. The reference path's code did not change, so
# its rows in docs/results/fast-path-equivalence.csv stand; `python3
# docs/results/equivalence_table.py docs/results/fast-path-equivalence.csv
# docs/results/fast-path-unet.csv` compares by the same rule.
# Trials: 2 precisions × 3 training seeds = 6 (1 collect, 6 train, 6 sample, 6 analyze jobs).
name: fast-path-unet
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: unet, unet: {model_dim: 16}, kernels: fast}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 2500, batch_size: 64, learning_rate: 4.0e-4, ema_rate: 0.995,
            horizon: 64, skip: 8}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 100
    temperature: 1.0
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  - train.train.bf16: [false, true]
    sample.bf16: [false, true]
parameters:
  # One value: the model as fast-path-equivalence.yaml names it, so that the table names it too.
  train.model: {values: [{architecture: unet, unet: {model_dim: 16}, kernels: fast}]}
  train.train.seed: {values: [0, 1, 2]}
