# Fourier state features for Eq-Net (beyond the paper; docs/calibration.md, docs/reproduction-fourier.md).
# The plain Eq-Net of arch-compare-maze.yaml sees raw (x, y) and has to build the maze's
# periodic corridor grid out of linear maps and Mish; at CPU scale its plans follow corridors
# but die turning a little past an intersection. `fourier_features: K` also feeds it
# sin(πkx), cos(πkx), k = 1..K, of each normalised coordinate (k = 5 has the grid's period).
# The map is pointwise in time, so the network stays shift-equivariant and its receptive
# field is unchanged (49 of the 64-state plan); it adds (2·2K)·C·3 weights to the first conv.
#
# CPU-scale default: the comparison's Eq-Net (64 ch, 6 hidden blocks, KER 4) with K = 0 and
# K = 8, and as the control the comparison's U-Net with K = 8 (do the features alone make a
# network compose?); everything else as in arch-compare-maze.yaml except the sampler, which
# takes the paper's 500 DDPM steps (100 in the other Maze files), so the K = 0 trials are that
# file's Eq-Net train and analyze jobs, and sampling-steps.yaml's 500-step sample jobs. A
# 10,000-step train job takes about 35 minutes on one core for the Eq-Net and 25 for the U-Net,
# a 500-step sample job about 3; the 6 new trials run in about 2.5 hours on two workers of one
# thread each.
# Measured (docs/reproduction-fourier.md, "Fourier state features", seeds 0–2, 10,000 steps, 500 DDPM
#   steps): Eq-Net + Fourier completion 63.2 %, novel and complete 43.7 %; plain Eq-Net 5.5 % and
#   0.8 %; the U-Net + Fourier control completes 100 % and 0 % is novel: the features ground a
#   network without making it compose.
# Trials: 3 models × 3 training seeds = 9 (3 shared with arch-compare-maze.yaml).
#
# Paper scale: as in arch-compare-maze.yaml (Eq-Net {channels: 256, depth: 15,
#   kernel_expansion_rate: 10}, 500,000 steps of batch 256, 500 sampling steps).
name: fourier-features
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
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}}
parameters:
  train.train.seed: {values: [0, 1, 2]}
