# Sampling temperature (the scale of the initial noise): paper Appendix "Does High-Temperature
# Sampling Impact Compositionality", Table table:high_temp_sampling (U-Net, DiT, Eq-Net). From 0.1
# to 2 nothing changes (novel: U-Net 0 %, DiT ≈ 2–3 %, Eq-Net ≈ 80 %; completion ≈ 99–100 %);
# at 4 completion collapses (Eq-Net 26 %, U-Net and DiT 0 %) with no gain in novelty (docs/spec.md §6).
#
# CPU-scale default: Maze 5×5, 50 demonstrations (collect seed 0); Eq-Net 64 ch, 6 hidden blocks,
#   KER 4 (receptive field 49 of the 64-state plan); U-Net model_dim 16 (×1,2,4,8); DiT d_model 64,
#   depth 4, 4 heads; continuous time, ε-prediction; 10,000 steps, batch 64, lr 1e-3, EMA 0.995,
#   horizon 64 × skip 8; 200 samples, 100 DDPM steps, temperature 0.1, 0.25, 0.5, 1, 2, 4;
#   receptive-field and shift-equivariance analyses (16 samples of 50 steps).
# Measured (docs/reproduction-ablations.md, "Sampling temperature", seed 0 of the U-Net and of the Fourier
#   Eq-Net): with the sampler's default clipping of the clean estimate, no temperature up to 4
#   changes completion (U-Net 99.5-100 %, Eq-Net 55.5-60 %) or novelty; with
#   sample.unclipped: true both complete 0 % at 4, the paper's collapse, and nothing changes below.
# Trials: 3 architectures × 3 training seeds × 6 temperatures = 54, but only the sample stage
# varies: 1 collect, 9 train, 54 sample and 9 analyze jobs, and the train jobs (and the
# temperature-0.5 samples) are those of arch-compare-maze.yaml.
#
# Paper scale (edit the values below, or fix them under `parameters`, e.g.
#   train.train.steps: {value: 500000}):
#   Eq-Net {channels: 256, depth: 15, kernel_expansion_rate: 10}; U-Net {model_dim: 64};
#   DiT {d_model: 256, depth: 8, heads: 4}; Maze 11×11 with 316 demonstrations at horizon 128 ×
#   skip 8 (see arch-compare-maze.yaml)
#   train: batch_size 256, learning_rate 2.0e-4, ema_rate 0.9999, steps 500000 or more (docs/spec.md §4)
#   sample: steps 500, count 1000; the table's temperatures are 0.1, 0.5, 1, 2, 4
name: temperature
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
  - train.model:
      - {architecture: unet, unet: {model_dim: 16}}
      - {architecture: dit, dit: {d_model: 64, depth: 4, heads: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
parameters:
  train.train.seed: {values: [0, 1, 2]}
  sample.temperature: {values: [0.1, 0.25, 0.5, 1, 2, 4]}
