# sweep compdiffuser-backbone as submitted, from docs/sweeps/compdiffuser-backbone.yaml
# regenerate: stitchlab sweep submit docs/sweeps/compdiffuser-backbone.yaml
# CompDiffuser's chunking on a backbone that grounds on its own: the Eq-Net with Fourier
# features (64 channels, 6 hidden blocks, KER 4, K = 8), which as a whole-plan planner completes
# most of its Maze 5×5 plans at 10,000 steps (fourier-features.yaml), as the chunk network
# beside the U-Net control, on the calibration dataset (collect seed 0, training seed 0). Both
# are compdiffuser-schedule.yaml's noise-target network trained with its endpoint-conditioned
# sides inpainted (5 chunks of 32 states overlapping by 8, skip 4, 10,000 steps, 100 sampler
# steps; the U-Net's train job is that file's), sampled in both schedules with sample seed 2, a
# new draw of 200 plans whose results also say where along the plan the agent was killed
# (killed_in_overlap_rate against overlap_share, killed_in_first_chunk_rate against
# first_chunk_share; docs/replanning.md, "CompDiffuser's backbone"). The U-Net also runs with
# half its window overlapping each neighbour (16 of 32 states, nearer the released 56 of 160
# than 8 of 32), in 7 chunks for the same 128-state plan. Each network is also
# trained with 30 % of its windows drawn to begin where a demonstration begins
# (train.start_windows), where every first chunk begins and uniform windows rarely do.
# Cost: a train job 8 (U-Net) to 13 (Eq-Net) minutes of one core; a sample job under a minute.
name: compdiffuser-backbone
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    priority: 30
    model: {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 32, skip: 4, free_start: true, endpoint_conditions: 0.5,
            inpaint_endpoint_conditions: true, seed: 0}
  sample:
    kind: sample
    after: train
    priority: 30
    count: 200
    steps: 100
    temperature: 0.5
    chunks: 5
    seed: 2
  analyze:
    kind: analyze
    after: train
    priority: 30
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  - train.model:
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}, neighbour_overlap: 8}
      - {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 16}
    sample.chunks: [5, 5, 7]
parameters:
  train.train.start_windows: {values: [0, 0.3]}
  sample.chunk_schedule: {values: [parallel, interleaved]}
