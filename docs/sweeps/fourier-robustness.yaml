# How robust the Fourier state features' effect is (docs/reproduction-fourier.md, "Robustness"),
# on held-out demonstrations (collect seed 1, as fourier-features-heldout.yaml,
# whose Eq-Net + Fourier K = 8 trials on that dataset are the reference: same collect job, same
# settings, same training seeds). Two variants of that Eq-Net:
#   - K = 4: sin(πkx), cos(πkx) for k = 1..4 only, leaving out k = 5, the period of the 5×5
#     maze's corridor grid (a normalised cell is 0.4 wide). If the features ground the Eq-Net by
#     handing it the grid's frequency, K = 4 should ground it less;
#   - K = 8 with the standard positional encoding added to every block (the paper's "+PosEnc"
#     control, which breaks shift equivariance): if composition needs equivariance, its novelty
#     should fall while completion holds.
# The DiT with the features, a control with neither locality nor shift equivariance, is
# fourier-dit-control.yaml, on the same dataset.
# Everything else is fourier-features-heldout.yaml's: Maze 5×5, 50 demonstrations, Eq-Net 64 ch,
# 6 hidden blocks, KER 4; 10,000 steps of batch 64 at lr 1e-3, EMA 0.995; 200 plans of 500 DDPM
# steps at temperature 0.5.
# Trials: 2 models × 3 training seeds = 6; about 30 minutes on two one-thread job slots (a
# 10,000-step train job: about 8 minutes on the fast path).
name: fourier-robustness
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 1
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
                                      fourier_features: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8, positional_encoding: standard}}
parameters:
  train.train.seed: {values: [0, 1, 2]}
