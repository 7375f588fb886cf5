# Steerability by inpainting on goal-conditioned Maze (Maze-GC): paper §4.5, Table
# table:gc_results (Maze-GC rows) and Figure fig:gc_demo. Start and goal are inpainted into the
# plan (train: first state given clean, last train.goal_states = 3 states pinned to the goal, the
# ≈ 25 of 512 released; sample: goal_conditioned), on edge start-goal pairs that no training walk
# connects, so success needs stitching. Paper completion U-Net 0 %, U-Net+Aug 0.44 % (0.044 % in
# the released arrays), Eq-Net+PosEnc 13.4 %, Eq-Net 83.8 % (±6.4); unique successful paths 0 /
# 0.09 / 11.2 / 116.8 (docs/spec.md §6).
#
# CPU-scale default: Maze-GC 5×5, the released dataset (collect.count 50 corner-to-corner walks
#   and their 3 mirror images, plus 80 border-to-corner walks: 280 trajectories; collect seed 0;
#   the collect result reports the evaluation pairs); Eq-Net 64 ch, 6 hidden blocks, KER 4
#   (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); continuous time,
#   ε-prediction (the released runs predicted clean); 10,000 steps, batch 64, lr 1e-3, EMA 0.995,
#   horizon 64 × skip 8 (covers the 500-step walks); 200 goal-conditioned samples spread over
#   the evaluation pairs, 500 DDPM steps as in the paper (1–2 minutes of one core; with
#   sample.steps 100, about 1 minute, the Fourier Eq-Net succeeds 44.8 % instead of 58.0 %,
#   docs/reproduction.md), temperature 0.5; receptive-field and shift-equivariance analyses (16
#   samples of 50 steps).
# Measured (docs/reproduction.md, "Maze-GC", seeds 0–2, 10,000 steps, 500 DDPM steps): success
#   U-Net 1.7 %, U-Net+Aug 3.5 %, Eq-Net+PosEnc 10.8 %, Eq-Net 10.8 %, Eq-Net + Fourier 58.0 %.
#   Unlike the paper's (83.8 %), the plain Eq-Net is not grounded at this scale, too far from it
#   for the gap to +PosEnc to show.
# Trials: 5 variants × 3 training seeds = 15 (1 collect, 15 train, 15 sample, 15 analyze jobs).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net entries {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net entries
#   {model_dim: 64}
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: temperature 0.5, rollouts_per_pair 500 (as the paper's released arrays: 500
#   rollouts for each of their 11 evaluation pairs; 6,000 plans for collect seed 0's 12 pairs),
#   whose result value unique_successful_paths_per_pair is the paper's "unique paths" (distinct
#   successful paths per pair, averaged over the pairs), beside unique_successful_outcomes over
#   all pairs
name: maze-gc
stages:
  collect:
    kind: collect
    task: {kind: maze_gc, maze: {size: 5}}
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
    goal_conditioned: true
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  # U-Net, U-Net+Aug, Eq-Net+PosEnc, Eq-Net (the table's columns), and beyond the paper the
  # Eq-Net with Fourier state features (fourier-features.yaml).
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      positional_encoding: released}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
    train.train.shift_augmentation: [false, true, false, false, false]
parameters:
  train.train.seed: {values: [0, 1, 2]}
