# sweep replanning as submitted, from docs/sweeps/replanning.yaml
# regenerate: stitchlab sweep submit docs/sweeps/replanning.yaml
# The paper's replanning comparison (Figure "replanning", section "Replanning During Inference vs
# Architectural Design") on Maze 5×5, held-out demonstrations: Diffusion Policy, which plans
# short windows and replans from the simulated state, and CompDiffuser, which denoises
# overlapping chunks together, each conditioned on its neighbours, beside the Eq-Net with
# Fourier features and the U-Net control of fourier-features-heldout.yaml (docs/replanning.md).
# Diffusion Policy in the paper's navigation form (its Table "diffusion_policy_params", Maze):
#   - To 1: the present state inpainted as the window's first state;
#   - Tp 16 planned states, Ta 15 executed before replanning; here every planner plans states
#     `skip` = 8 environment steps apart, so a plan spans 120 control steps and a 500-step
#     episode takes 5 plans;
#   - noise prediction, 100 sampler steps;
#   - the Chi U-Net backbone (FiLM), at a CPU scale: model_dim 32, widths (1, 2, 4), kernel 5,
#     E 64 (the paper's 256-wide network has 65.2 million parameters; this one 1.1
#     million); as in the paper, and with the Fourier state features (K = 8) that the Eq-Net
#     and the U-Net here carry, so that the comparison differs in chunking alone.
# CompDiffuser in the paper's navigation form (its Table "compdiffuser_params"):
#   - 5 chunks of 32 states denoised in parallel, 128 states in all, so neighbours overlap by 8
#     (model.neighbour_overlap, sample.chunks); at skip 4 the plan spans 508 control steps;
#   - clean prediction, 100 sampler steps, a U-Net backbone: the control's, model_dim 16 with
#     Fourier features K = 8, on 32 + 2 · 8 states;
#   - the paper's modifications: each chunk's neighbours noised at its own level with noise of
#     their own, the start (and the maze's goal corner) repeated to fill the outer overlaps,
#     exponential blending with β = 2 on the overlaps only.
# Budget: 10,000 steps of batch 64 at lr 1e-3, EMA 0.995, as the other two (not calibrated for
# Diffusion Policy yet: its settings are the paper's, scaled). The Eq-Net and U-Net trials are
# fourier-features-heldout.yaml's collect-seed-1 trials spec for spec, so a coordinator that ran
# that file reuses their jobs.
# Trials: 5 planners × 3 training seeds = 15 on collect seed 1. The Diffusion Policy and
# CompDiffuser jobs cost about 25 minutes of one core per seed.
name: replanning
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
                                      fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}}
      - {architecture: chi_unet, time_embedding_dim: 64,
         chi_unet: {model_dim: 32, dim_mults: [1, 2, 4], kernel_size: 5}}
      - {architecture: chi_unet, time_embedding_dim: 64,
         chi_unet: {model_dim: 32, dim_mults: [1, 2, 4], kernel_size: 5, fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
    train.diffusion.prediction: [noise, noise, noise, noise, clean]
    train.train.horizon: [64, 64, 16, 16, 32]
    train.train.skip: [8, 8, 8, 8, 4]
    train.train.free_start: [false, false, false, false, true]
    sample.steps: [500, 500, 100, 100, 100]
    sample.execution_horizon: [0, 0, 15, 15, 0]
    sample.chunks: [0, 0, 0, 0, 5]
    train.priority: [10, 0, 5, 5, 5]
parameters:
  train.train.seed: {values: [0, 1, 2]}
