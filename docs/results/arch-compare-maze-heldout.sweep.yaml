# sweep arch-compare-maze-heldout as submitted, from docs/sweeps/arch-compare-maze.yaml with 2 overrides
# regenerate: stitchlab sweep submit docs/sweeps/arch-compare-maze.yaml --set 'name=arch-compare-maze-heldout' --set 'parameters.collect.seed={values: [1, 2]}'
# Architecture comparison on Maze: paper §4.1, Figure fig:architecture (Maze panel; completion
# per architecture in Appendix Figure fig:appendix_complete). U-Net and DiT reproduce training
# paths (paper, 11×11: novel 0 % and ≈ 1–3 %), while Eq-Net composes new ones (novel ≈ 80 %), all
# at ≈ 97–100 % completion (docs/spec.md §6).
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0: 44 of the 252 paths);
#   Eq-Net 64 ch, 6 hidden blocks, KER 4 (kernels 3,3,3,3,5,5,5,5: receptive field 49 of the
#   64-state plan, the paper's 97/128 ratio); U-Net model_dim 16 (×1,2,4,8); DiT d_model 64,
#   depth 4, 4 heads; continuous time, ε-prediction; 10,000 steps, batch 64, lr 1e-3, EMA 0.995
#   (the budget at which the plain Eq-Net first composed in docs/calibration.md); horizon 64 × skip
#   8 (505 states cover the 500-step episode); 200 samples, 100 DDPM steps, temperature 0.5;
#   receptive-field and shift-equivariance analyses (16 samples of 50 steps) of each model.
#   A 10,000-step train job takes about 25 minutes on one core for the U-Net, 37 for the
#   Eq-Net and 83 for the DiT; two workers with --threads 1 run the file in about 3.7 hours
#   (docs/reproduction.md).
# Measured (docs/reproduction.md, "Maze 5×5, architecture comparison", seeds 0–2, 10,000 steps;
#   the DiT with train.bf16): completion U-Net 99.8 %, DiT 34.2 %, Eq-Net 4.2 %; novel and
#   complete 0 %, 6.0 % and 1.3 %. The U-Net memorizes, as in the paper; unlike the paper's, the
#   plain Eq-Net is grounded only in part at this scale (most plans die at a turn).
# Trials: 3 architectures × 3 training seeds = 9 (1 collect, 9 train, 9 sample, 9 analyze jobs).
# The stages are written the same way in every Maze 5×5 file of this folder, so identical train
# jobs are shared with them (sampling-steps, temperature, time-form, prediction-target, ...).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net {model_dim: 64};
#   DiT {d_model: 256, depth: 8, heads: 4}
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 500, temperature 0.5, count 10000 (the paper evaluated 10,000 rollouts)
#   Maze 11×11 with 316 demonstrations (the override below).
#
# Maze 11×11 (the paper's main maze; episodes of 1000 steps): add under `parameters`
#   collect.task.maze.size: {value: 11}
#   collect.count: {value: 316}
#   train.train.horizon: {value: 128}
# (horizon 128 × skip 8 = 1017 states, the paper's horizon), and in the Eq-Net entry of `zip`
# set kernel_expansion_rate: 2 (receptive field 81 of 128) or, at paper scale, KER 10 (97 of 128).
name: arch-compare-maze
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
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
    steps: 100
    temperature: 0.5
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
zip:
  # The Eq-Net trains first: it is the slowest per step, so starting it first shortens the sweep.
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
    train.priority: [0, 0, 10]
parameters:
  train.train.seed: {values: [0, 1, 2]}
