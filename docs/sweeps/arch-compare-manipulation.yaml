# Architecture comparison on the manipulation tasks: paper §4.1, Figure fig:architecture
# (Block-Stack, Well-Plate and Lights panels). Eq-Net composes more novel outcomes (new stacking
# orders, new plate configurations, new sets of lights) than U-Net and DiT in every task (paper
# datasets: Block-Stack 100 of the 720 orders, Well-Plate 50 of 7056 outcomes, Lights 1000 of
# 2^16; 500, 500 and 2500 evaluations; docs/spec.md §1). State (x, y, z, gripper) of the end effector.
# Simulated here in Bullet (sim/): episodes of 1200, 600 and 500 steps, the demonstrations
# finishing by about 1110, 470 and 250.
#
# CPU-scale default: the paper's dataset sizes (block_stack 100, well_plate 50, lights 1000
#   demonstrations; collect seed 0; episode lengths the tasks' defaults); Eq-Net 64 ch, 6 hidden
#   blocks, KER 4 (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); DiT
#   d_model 64, depth 4, 4 heads; continuous time, clean prediction, batch 64 (the paper's
#   manipulation settings, docs/spec.md §4); 3000 steps, lr 1e-3, EMA 0.995; skip 8 (no more than the
#   demonstrator's 8-step dwell at grasps, places and presses, task.dwell_steps, or plans cannot
#   express them) with horizon 160 for Block-Stack (1273 states) and 64 for Well-Plate and
#   Lights (505); 200 samples, 50 DDPM steps, temperature 0.5; receptive-field and
#   shift-equivariance analyses.
# Trials: 3 tasks × 3 architectures × 3 training seeds = 27 (3 collect, 27 train, 27 sample,
# 27 analyze jobs).
# Measured (docs/reproduction-manipulation.md, seed 0): at this default no architecture is
#   grounded (at most 5 % of the plans complete), so novelty compares on a few plans; the Eq-Net
#   is the most local in every task. With train.train.steps: 10000 (seeds 0-2) the U-Net
#   completes 31.5 % of its Well-Plate plans, every one a demonstration's, while the Eq-Net's
#   few complete plans (and the DiT's) are all novel; on Lights the Eq-Net is 9.2 % novel and
#   complete against the U-Net's 2.2 %, but the DiT (BF16) 12.7 %. With
#   train.model.eqnet.fourier_features: 8 the Lights Eq-Net reaches 13.0 % at 10000 steps
#   (seeds 0-2) and 16.7 % at 20000 (seeds 0-2), the DiT at 20000 steps 26.5 % (seeds 0-1).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 128, depth: 25, kernel_expansion_rate: 5} (the paper's manipulation Eq-Net;
#   its navigation one is 256 ch / 15 layers / KER 10); U-Net {model_dim: 64}; DiT {d_model: 256,
#   depth: 8, heads: 4}
#   horizon 512 for Eq-Net and U-Net (skip 3 on Block-Stack, 2 on Well-Plate, 1 on Lights), 128
#   for DiT (skip 10 with task.dwell_steps 10 on Block-Stack, 8 on Well-Plate, 4 on Lights): move
#   train.train.skip into the zips
#   train: batch_size 64, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 100 (the paper's manipulation setting), temperature 0.5, count 500 (Block-Stack,
#   Well-Plate) and 2500 (Lights)
name: arch-compare-manipulation
stages:
  collect:
    kind: collect
    task: {kind: block_stack}
    count: 100
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
    diffusion: {form: continuous, prediction: clean}
    train: {steps: 3000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 160, skip: 8}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 50
    temperature: 0.5
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
zip:
  # Each task with its dataset size and plan horizon.
  - collect.task: [{kind: block_stack}, {kind: well_plate}, {kind: lights}]
    collect.count: [100, 50, 1000]
    train.train.horizon: [160, 64, 64]
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
parameters:
  train.train.seed: {values: [0, 1, 2]}
