# BF16 compute against the reference path (docs/fast-path-equivalence.md, "BF16 compute"): the
# networks of fast-path-equivalence.yaml, trained, sampled and analysed on the fast path with BF16
# compute (train.train.bf16 and sample.bf16: bfloat16 convolution inputs, weights and gradients
# with float32 accumulation; the weights, the optimiser and the sampler state stay float32),
# over training seeds 0–2. Its means are held against the reference path's seed-to-seed spread
# in fast-path-equivalence.csv (same collect job, same settings, same seeds): BF16 may become a
# default only where it stays inside it.
#
# Three networks, each exactly as its own file has it:
#   - the demo's Eq-Net and U-Net (demo.yaml): Eq-Net 64 ch, 6 hidden blocks, KER 4; U-Net
#     model_dim 16 ×(1, 2, 4, 8); 2,500 steps at lr 4e-4, 100 DDPM steps at temperature 1;
#   - the Fourier Eq-Net of fourier-features.yaml (K = 8): 10,000 steps at lr 1e-3, 500 DDPM
#     steps at temperature 0.5.
# Trials: 3 models × 3 training seeds = 9 (1 collect, 9 train, 9 sample, 9 analyze jobs).
name: fast-path-bf16
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4},
            kernels: fast}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 64, skip: 8, bf16: true}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 500
    temperature: 0.5
    bf16: true
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  - train.model: [{architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4},
                   kernels: fast},
                  {architecture: unet, unet: {model_dim: 16}, kernels: fast},
                  {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                                fourier_features: 8}, kernels: fast}]
    train.train.steps: [2500, 2500, 10000]
    train.train.learning_rate: [4.0e-4, 4.0e-4, 1.0e-3]
    sample.steps: [100, 100, 500]
    sample.temperature: [1.0, 1.0, 0.5]
parameters:
  train.train.seed: {values: [0, 1, 2]}
