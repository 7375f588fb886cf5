# The fast path against the reference path (docs/fast-path-equivalence.md, "The same science on both paths"): the same
# study trained, sampled and analysed on each, over training seeds 0–2, so that the fast path's
# means can be held against the reference path's seed-to-seed spread (floating-point summation
# order differs between the paths, so single runs diverge in detail; distributions must not).
#
# Three networks, each exactly as its own file has it:
#   - the demo's Eq-Net and U-Net (demo.yaml): Eq-Net 64 ch, 6 hidden blocks, KER 4; U-Net
#     model_dim 16 ×(1, 2, 4, 8); 2,500 steps at lr 4e-4, 100 DDPM steps at temperature 1;
#   - the Fourier Eq-Net of fourier-features.yaml (K = 8): 10,000 steps at lr 1e-3, 500 DDPM
#     steps at temperature 0.5.
# The DiT had no fast path when this file ran; fast-path-dit.yaml compares the one it has since.
# Trials: 3 models × 2 paths × 3 training seeds = 18 (1 collect, 18 train, 18 sample, 18
# analyze jobs); two one-thread workers ran the file in 76 minutes on 2026-12-22.
name: fast-path-equivalence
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
  # demo.yaml's Eq-Net and U-Net with its train and sample settings; fourier-features.yaml's
  # Fourier Eq-Net with its own.
  - train.model: [{architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}},
                  {architecture: unet, unet: {model_dim: 16}},
                  {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                                fourier_features: 8}}]
    train.train.steps: [2500, 2500, 10000]
    train.train.learning_rate: [4.0e-4, 4.0e-4, 1.0e-3]
    sample.steps: [100, 100, 500]
    sample.temperature: [1.0, 1.0, 0.5]
parameters:
  train.model.kernels: {values: [fast, reference]}
  train.train.seed: {values: [0, 1, 2]}
