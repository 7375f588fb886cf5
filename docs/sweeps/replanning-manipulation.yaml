# The paper's replanning comparison (Figure "replanning", section "Replanning During Inference vs
# Architectural Design") on the manipulation tasks Block-Stack, Well-Plate and Lights, held-out
# demonstrations (collect seed 1, as replanning.yaml): Diffusion Policy, which plans short
# windows and replans from the simulated state, and CompDiffuser, which denoises overlapping
# chunks together, each conditioned on its neighbours, beside the Eq-Net and the U-Net control
# of arch-compare-manipulation.yaml (docs/replanning.md).
# Diffusion Policy in the paper's manipulation form (its Table "diffusion_policy_params"):
#   - To stacked proprioceptive states through an encoder (chi_unet.observation_states, with
#     train.free_start): Block-Stack To 6, Well-Plate To 2; the table has no Lights column, and
#     Lights takes Well-Plate's To 2: like Well-Plate (600-step episodes) it is a short task
#     (500-step episodes, 64-state plans here) where Block-Stack is a long one (1,200 steps, 160
#     states), and To 2 is Chi et al.'s default for state observations;
#   - Tp 16 planned states, Ta 16 executed before replanning; here every planner plans states
#     `skip` = 8 environment steps apart, so a plan covers 128 control steps, and an episode
#     takes 10 plans (Block-Stack), 5 (Well-Plate) or 4 (Lights);
#   - noise prediction, 100 sampler steps; state only (the paper's ResNet18 image encoder has no
#     counterpart: these tasks have no camera);
#   - the Chi U-Net backbone (FiLM) at the CPU scale replanning-calibration.yaml chose on Maze
#     5×5's collect seed 0 (docs/replanning.md): model_dim 64, widths (1, 2, 4), kernel 5, E 64,
#     trained 30,000 steps (at 10,000 it completed under a quarter of its maze plans;
#     CleanDiffuser's 256-wide network has 68.9 million parameters with these encoders). No
#     Fourier features: no planner of this file has them, as arch-compare-manipulation.yaml's
#     do not.
# CompDiffuser in the paper's manipulation form (its Table "compdiffuser_params"): 5 chunks of
#   128 states, 512 in all, the U-Net planners' horizon, so neighbours overlap by 32 (5 · 128 −
#   4 · 32 = 512: a quarter of a chunk). Scaled here to arch-compare-manipulation.yaml's CPU
#   horizons, 5 chunks kept:
#   - Well-Plate and Lights (64 states): 5 chunks of 16 overlapping by 4, 5 · 16 − 4 · 4 = 64,
#     the paper's proportions exactly;
#   - Block-Stack (160 states): a quarter, 40 states overlapping by 10, is refused (the U-Net's
#     levels need 8 to divide 40 + 2 · 10), so 5 chunks of 40 overlapping by 8, 5 · 40 − 4 · 8 =
#     168 states (1,336 control steps, past the 1,200-step episode as the 160-state plans are);
#   - clean prediction, 100 sampler steps, a U-Net backbone: the control's, model_dim 16, on the
#     chunk and both overlaps (24 and 56 states), so that those two rows differ in chunking alone;
#   - the paper's modifications: each chunk's neighbours noised at its own level with noise of
#     their own, the start repeated to fill the first overlap (these tasks have no goal state:
#     the last chunk's own last states fill the other), exponential blending with β = 2 on the
#     overlaps only. Executed open loop, as every whole plan.
# Budget and the rest: arch-compare-manipulation.yaml's CPU scale at 10,000 steps (its default of
#   3,000 grounds no planner on any of these tasks; at 10,000 the U-Net memorizes on Well-Plate
#   and the Eq-Net leads it on Lights, docs/reproduction-manipulation.md), batch 64 at lr 1e-3,
#   EMA 0.995, skip 8, 200 samples of 100 DDPM steps (the paper's Diffusion Policy and
#   CompDiffuser count; every planner here samples with as many, so that they differ in
#   chunking alone) at temperature 0.5, receptive-field and shift-equivariance analyses (not
#   calibrated on these tasks for the chunked planners: their settings are the paper's, scaled,
#   and Diffusion Policy's budget and width the maze calibration's). The Eq-Net
#   (64 ch, 6 blocks, KER 4) and U-Net (model_dim 16) train jobs are arch-compare-manipulation.yaml's
#   with --set collect.seed=1 --set train.train.steps=10000, spec for spec, so a coordinator that
#   ran that reuses them. The analyze stage also reports Diffusion Policy's field over its
#   executed episode (executed_states: ⌈episode steps / 8⌉ + 1) and measures CompDiffuser's over
#   the stitched plan (chunks: 5), the terms of the whole plans'.
# Trials: 3 tasks × 4 planners × 3 training seeds = 36 (3 collect, 36 train, 36 sample,
#   36 analyze jobs).
# Cost, an estimate from rates measured on other tasks (fast path, one thread per job): the
#   Eq-Net's and the U-Net's 10,000 steps about 8 minutes at horizon 64 (Maze 5×5,
#   docs/results/fast-path-equivalence.csv, fast-path-unet.csv), so about 20 at Block-Stack's
#   160; Diffusion Policy's 30,000 steps of the 64-wide network about 45 minutes on the Chi U-Net's
#   fast path (replanning-calibration.csv: 31 minutes for 20,000 steps beside other jobs),
#   CompDiffuser's 14–17 (10–12 steps/s, replanning.csv); sample and analyze jobs 1–3 minutes a
#   trial. About 3.5 hours of one core per training seed, 10–11 hours for the file, 5–5.5 on two
#   one-thread workers.
name: replanning-manipulation
stages:
  collect:
    kind: collect
    task: {kind: block_stack}
    count: 100
    seed: 1
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
    diffusion: {form: continuous, prediction: clean}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 160, skip: 8}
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
zip:
  # Each task with its dataset size, then each planner on it: Eq-Net, U-Net, Diffusion Policy,
  # CompDiffuser (every list is in that order).
  - collect.task: [{kind: block_stack}, {kind: block_stack}, {kind: block_stack}, {kind: block_stack},
                   {kind: well_plate}, {kind: well_plate}, {kind: well_plate}, {kind: well_plate},
                   {kind: lights}, {kind: lights}, {kind: lights}, {kind: lights}]
    collect.count: [100, 100, 100, 100, 50, 50, 50, 50, 1000, 1000, 1000, 1000]
    train.model:
      # Block-Stack
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: chi_unet, time_embedding_dim: 64,
         chi_unet: {model_dim: 64, dim_mults: [1, 2, 4], kernel_size: 5, observation_states: 6}}
      - {architecture: unet, unet: {model_dim: 16}, neighbour_overlap: 8}
      # Well-Plate
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: chi_unet, time_embedding_dim: 64,
         chi_unet: {model_dim: 64, dim_mults: [1, 2, 4], kernel_size: 5, observation_states: 2}}
      - {architecture: unet, unet: {model_dim: 16}, neighbour_overlap: 4}
      # Lights
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: chi_unet, time_embedding_dim: 64,
         chi_unet: {model_dim: 64, dim_mults: [1, 2, 4], kernel_size: 5, observation_states: 2}}
      - {architecture: unet, unet: {model_dim: 16}, neighbour_overlap: 4}
    train.diffusion.prediction: [clean, clean, noise, clean, clean, clean, noise, clean,
                                 clean, clean, noise, clean]
    train.train.steps: [10000, 10000, 30000, 10000, 10000, 10000, 30000, 10000,
                        10000, 10000, 30000, 10000]
    train.train.horizon: [160, 160, 16, 40, 64, 64, 16, 16, 64, 64, 16, 16]
    train.train.free_start: [false, false, true, true, false, false, true, true,
                             false, false, true, true]
    train.priority: [10, 0, 5, 5, 10, 0, 5, 5, 10, 0, 5, 5]
    sample.execution_horizon: [0, 0, 16, 0, 0, 0, 16, 0, 0, 0, 16, 0]
    sample.chunks: [0, 0, 0, 5, 0, 0, 0, 5, 0, 0, 0, 5]
    analyze.executed_states: [0, 0, 151, 0, 0, 0, 76, 0, 0, 0, 64, 0]
    analyze.chunks: [0, 0, 0, 5, 0, 0, 0, 5, 0, 0, 0, 5]
parameters:
  train.train.seed: {values: [0, 1, 2]}
