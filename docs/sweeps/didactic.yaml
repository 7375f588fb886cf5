# Didactic steerability: paper §4.5, Table table:gc_results (Didactic row) and Figure
# fig:eyecatcher (right). Three training trajectories (pick-and-place inside area A, inside B, and
# a move between them); the test picks in A and places in B, with start and goal inpainted
# (sample.goal_conditioned), which needs composition. Paper: Eq-Net succeeds in 77 % of 100
# evaluations, U-Net and DiT in 0 % (docs/spec.md §6). State (x, y, z, gripper). Simulated here in Bullet
# (sim/didactic.h): 300-step episodes; the demonstrations finish by step 140 and the composed
# task takes about 170.
#
# CPU-scale default: the 3 demonstrations (collect seed 0); Eq-Net 64 ch, 6 hidden blocks, KER 4
#   (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); DiT d_model 64,
#   depth 4, 4 heads; continuous time, clean prediction, batch 64 (the paper's manipulation
#   settings); 3000 steps, lr 1e-3, EMA 0.995; horizon 64 × skip 4 (253 states; the skip stays
#   within the demonstrator's 8-step dwell at grasps and places, task.dwell_steps); 100
#   goal-conditioned samples (the paper's 100 evaluations), 50 DDPM steps, temperature 0.5;
#   receptive-field and shift-equivariance analyses.
# Measured (docs/reproduction-manipulation.md, "Didactic", three seeds, 3,000 steps): success
#   U-Net 0 %, DiT 0 % (both memorize, as in the paper), Eq-Net 0.3 % (one plan in 300), far
#   from the paper's 77 %; trained 10,000 steps (seed 0) it still succeeds 0 %.
# Trials: 3 architectures × 3 training seeds = 9 (1 collect, 9 train, 9 sample, 9 analyze jobs).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 128, depth: 25, kernel_expansion_rate: 5} (the paper's manipulation Eq-Net;
#   its navigation one is 256 ch / 15 layers / KER 10); U-Net {model_dim: 64}; DiT {d_model: 256,
#   depth: 8, heads: 4}
#   horizon 512 for Eq-Net and U-Net, 128 for DiT (move train.train.horizon and skip into the zip)
#   train: batch_size 64, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 100 (the paper's manipulation setting), temperature 0.5, count 100
name: didactic
stages:
  collect:
    kind: collect
    task: {kind: didactic}
    count: 3
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
    diffusion: {form: continuous, prediction: clean}
    train: {steps: 3000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 64, skip: 4}
  sample:
    kind: sample
    after: train
    count: 100
    steps: 50
    temperature: 0.5
    goal_conditioned: true
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
zip:
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
parameters:
  train.train.seed: {values: [0, 1, 2]}
