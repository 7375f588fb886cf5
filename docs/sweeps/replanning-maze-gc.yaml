# The paper's replanning comparison (Figure "replanning") on goal-conditioned Maze (Maze-GC, the
# paper's Table "gc_results" task): the planners of replanning.yaml, each steered to the
# evaluation pair's goal, on edge start-goal pairs that no training walk connects, held-out
# demonstrations (collect seed 1) (docs/replanning.md, "Goal conditioning (Maze-GC)").
#   - Eq-Net with Fourier features (K = 8) and the U-Net control with the same features:
#     maze-gc.yaml's way, start and goal inpainted (the last train.goal_states = 3 states of each
#     training window pinned to its demonstration's end);
#   - Diffusion Policy (To/Tp/Ta 1/16/15, the paper's Maze row), the present inpainted and the
#     goal read through the encoder (model.chi_unet.goal_condition), replanning from the
#     simulated state every 15 planned states (120 control steps), with and without the
#     features;
#   - CompDiffuser, 5 chunks of 32 states at skip 4 overlapping by 8, the first chunk reading the
#     pair's start repeated as its missing neighbour and the last the pair's goal (both also
#     inpainted).
# Settings as replanning.yaml's (10,000 steps of batch 64 at lr 1e-3, EMA 0.995; 500 DDPM steps
# for the whole-plan planners, as maze-gc.yaml, 100 for the chunked ones, the paper's), none tuned
# on Maze-GC, but for Diffusion Policy's: the setting replanning-calibration.yaml chose on Maze
# 5×5's collect seed 0 (docs/replanning.md), model_dim 64 and 30,000 steps, where at 10,000 it
# completed under a quarter of its plans. 200 goal-conditioned plans per trial, spread over the
# evaluation pairs in turn.
# Trials: 5 planners × 3 training seeds = 15 on collect seed 1; the Eq-Net's train and analyze jobs
# are maze-gc-per-pair.yaml's. Cost estimate (fast path, one thread per job; replanning.csv's
# rates on Maze 5×5): 7.5–20 minutes per Eq-Net or U-Net train job, about 45 per Diffusion Policy
# job (replanning-calibration.csv: 31 minutes for 20,000 of its 30,000 steps beside other jobs),
# 13–14 per CompDiffuser job, 1–3 per sample job: about 6.5 hours of one core, 3.3 on two
# one-thread workers.
name: replanning-maze-gc
stages:
  collect:
    kind: collect
    task: {kind: maze_gc, maze: {size: 5}}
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
    goal_conditioned: true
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
         chi_unet: {model_dim: 64, dim_mults: [1, 2, 4], kernel_size: 5, goal_condition: true}}
      - {architecture: chi_unet, time_embedding_dim: 64,
         chi_unet: {model_dim: 64, dim_mults: [1, 2, 4], kernel_size: 5, fourier_features: 8,
                    goal_condition: true}}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
    train.diffusion.prediction: [noise, noise, noise, noise, clean]
    train.train.steps: [10000, 10000, 30000, 30000, 10000]
    train.train.horizon: [64, 64, 16, 16, 32]
    train.train.skip: [8, 8, 8, 8, 4]
    train.train.free_start: [false, false, false, false, true]
    sample.steps: [500, 500, 100, 100, 100]
    sample.execution_horizon: [0, 0, 15, 15, 0]
    sample.chunks: [0, 0, 0, 0, 5]
    train.priority: [10, 0, 5, 5, 5]
parameters:
  train.train.seed: {values: [0, 1, 2]}
