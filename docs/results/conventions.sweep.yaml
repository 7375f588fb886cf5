# sweep conventions as submitted, from docs/sweeps/conventions.yaml
# regenerate: stitchlab sweep submit docs/sweeps/conventions.yaml
# The conventions the Maze 5×5 tables use, measured beside the alternatives on the held-out
# comparison (fourier-features-heldout.yaml's collect seed 1 trials, spec for spec: the stages
# `train`, `sample` and `analyze` are its jobs): the Eq-Net with Fourier features and the U-Net
# control, training seeds 0–2 (docs/reproduction.md, "Conventions").
#   - sample_unclipped: the sampler without clipping x̂0 to the normalised range at each step
#     (the tables clip, as Diffuser and CleanDiffuser do);
#   - analyze_sampler_step: the receptive field of one sampler step, ∂x_{t−1}/∂x_t, the paper's
#     wording, against the tables' ∂x̂0/∂x_t;
#   - analyze_50: the receptive field averaged over 50 samples, as the paper does, against the
#     tables' 16.
# Cost: a train job 8 (Eq-Net) to 11 (U-Net) minutes of one core, a sample job about two, an
# analysis one (16 samples) to three (50).
name: conventions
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
  sample_unclipped:
    kind: sample
    after: train
    count: 200
    steps: 500
    temperature: 0.5
    unclipped: true
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
  analyze_sampler_step:
    kind: analyze
    after: train
    receptive_field: true
    samples: 16
    steps: 50
    gradient_of: sampler_step
  analyze_50:
    kind: analyze
    after: train
    receptive_field: true
    samples: 50
    steps: 50
zip:
  - train.model:
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}}
    train.priority: [10, 0]
parameters:
  train.train.seed: {values: [0, 1, 2]}
