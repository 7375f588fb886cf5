# Locality vs shift equivariance (paper §4.2, Figure fig:comp_strategies; released 5×5 runs,
# distinct / novel paths by equality: Eq-Net 104 / 62, Eq-Net+PosEnc 80 / 38, U-Net+Aug 53 / 11,
# U-Net 42 / 0) at a budget where the variants ground. At locality-vs-equivariance.yaml's default
# (10,000 steps, raw coordinates) neither Eq-Net completes more than 9 % of its plans, so the
# ordering the paper reports cannot show (docs/reproduction-ablations.md, "Locality vs shift equivariance").
# Here every variant gets Fourier state features K = 8 and 20,000 steps, the recipe chosen on
# collect seed 0 (training-steps.yaml: the Eq-Net at 94 % completion, 62 % novel and complete;
# the U-Net with the features memorizes at 100 %, fourier-features.yaml), sampled with 500 DDPM
# steps, and is reported on held-out collect seed 1 with three training seeds. The features are
# pointwise in time: they leave each variant's locality and equivariance as they were
# (+PosEnc's positional encoding still breaks the Eq-Net's equivariance, the U-Net+Aug learns
# equivariance from shift augmentation).
# Trials: 4 variants × 3 training seeds = 12 (1 collect, 12 train, 12 sample, 12 analyze jobs).
# Cost estimate (fast path, one thread per job): 10,000 steps of the Fourier Eq-Net take 7.6–13.9
# minutes (docs/results/fast-path-equivalence.csv), of the Fourier U-Net 9–10.5
# (fourier-features-heldout.csv), so 16–28 per 20,000-step train job and 1–3 per 500-step sample
# job: about 4–5 hours of one core, 2–2.5 on two one-thread workers.
name: locality-vs-equivariance-grounded
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 1
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                         fourier_features: 8}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 20000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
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
  # Eq-Net, Eq-Net+PosEnc, U-Net+Aug, U-Net, each with Fourier state features K = 8.
  - train.model:
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8, positional_encoding: released}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}}
    train.train.shift_augmentation: [false, false, true, false]
parameters:
  train.train.seed: {values: [0, 1, 2]}
