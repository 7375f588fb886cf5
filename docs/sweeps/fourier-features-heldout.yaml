# The Fourier study (fourier-features.yaml) on held-out demonstrations: its settings (learning
# rate, steps, time scale, Fourier K = 8, the 500-step sampler) were all chosen on collect seed 0;
# this file reports the Eq-Net with Fourier features and the U-Net control on new datasets,
# collect seeds 1 and 2, each with training seeds 0, 1 and 2 (docs/reproduction-fourier.md, "Held-out
# demonstrations"). The plain Eq-Net, which does not ground at this budget on seed 0 (5.5 %
# completion), is left out.
# Everything else is fourier-features.yaml's: Maze 5×5, 50 demonstrations, Eq-Net 64 ch, 6
# hidden blocks, KER 4; U-Net model_dim 16; 10,000 steps of batch 64 at lr 1e-3, EMA 0.995;
# 200 plans of 500 DDPM steps at temperature 0.5. The Eq-Net's train jobs run first.
# Trials: 2 models × 2 datasets × 3 training seeds = 12; about an hour on two one-thread job
# slots (a 10,000-step train job: about 8 minutes for the Eq-Net, 11 for the U-Net).
name: fourier-features-heldout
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
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}}
    train.priority: [10, 0]
parameters:
  collect.seed: {values: [1, 2]}
  train.train.seed: {values: [0, 1, 2]}
