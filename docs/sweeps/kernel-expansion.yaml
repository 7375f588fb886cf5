# Eq-Net kernel expansion rate: paper Appendix "Kernel Size Tuning", Table appendix:ker_results
# (1000 generations per model). A kernel grows by 2 every KER hidden blocks, so a small KER means
# larger kernels (a wider receptive field): more consistent plans, less composition; a large KER
# the reverse. Paper (novel %, completion %): KER 6 (50.6, 99.1), 8 (75.2, 99.7), 10 (80.2, 99.5),
# 12 (86.9, 98.4), 16 (97.0, 96.5) (docs/spec.md §6).
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0); Eq-Net 64 ch at the paper's
#   depth of 15 hidden blocks (at the 6 blocks of the other files KER 8, 10, 12 and 16 would all
#   build the same all-3 kernels), with horizon 128 × skip 4 (509 states cover the 500-step
#   episode) so that the receptive field to horizon ratio is the paper's: receptive fields 133,
#   105, 97, 89 and 69 of 128 for KER 6, 8, 10, 12, 16; continuous time, ε-prediction; 3000
#   steps, batch 64, lr 1e-3, EMA 0.995; 200 samples, 50 DDPM steps, temperature 0.5;
#   receptive-field and shift-equivariance analyses.
# Trials: 5 rates × 3 training seeds = 15 (1 collect, 15 train, 15 sample, 15 analyze jobs). Each
# train step costs about 4–5× one of the 6-block, horizon-64 Eq-Net of the other files.
# Measured (docs/reproduction-ablations.md): at this default no plan of any rate completes after 3,000
#   steps (about 30 minutes per train job on one core), and half the runs blow up in their first
#   steps, which moves the locality more than the kernels do. For the novelty / completion
#   trade-off, add train.train.grad_clip: 1.0 (the worst run then recovered fully) and what
#   grounded the 6-block Eq-Net, train.model.eqnet.fourier_features: 8 with
#   train.train.steps: 20000 (3–4 hours per train job here).
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   train.model.eqnet.channels 256 (depth 15 as here); Maze 11×11 with 316 demonstrations
#   (collect.task.maze.size: 11, collect.count: 316) at horizon 128 × skip 8
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 500, temperature 0.5, count 1000
name: kernel-expansion
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 15, kernel_expansion_rate: 10}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 3000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 128, skip: 4}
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
parameters:
  train.model.eqnet.kernel_expansion_rate: {values: [6, 8, 10, 12, 16]}
  train.train.seed: {values: [0, 1, 2]}
