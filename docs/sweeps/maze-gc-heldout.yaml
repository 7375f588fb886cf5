# Maze-GC (maze-gc.yaml) on held-out demonstrations: its settings (those of the Maze 5×5
# study: learning rate, steps, time scale, Fourier K = 8, the 500-step sampler) were chosen on
# collect seed 0; this file reports the Eq-Net with Fourier features, which meets the Maze-GC
# targets there (success 58.0 %), and the U-Net control (1.7 %) on new datasets, collect seeds 1
# and 2, each with training seeds 0, 1 and 2 (docs/reproduction.md, "Maze-GC"). The plain
# Eq-Net, +PosEnc and U-Net+Aug, none grounded at this budget on seed 0 (10.8 %, 10.8 %,
# 3.5 %), are left out.
# Everything else is maze-gc.yaml's: Maze-GC 5×5, the released dataset's form (50 corner-to-
# corner walks, their mirror images and 80 border-to-corner walks), start and goal inpainted;
# Eq-Net 64 ch, 6 hidden blocks, KER 4; U-Net model_dim 16; 10,000 steps of batch 64 at lr
# 1e-3, EMA 0.995; 200 goal-conditioned plans of 500 DDPM steps at temperature 0.5.
# Trials: 2 models × 2 datasets × 3 training seeds = 12 (2 collect, 12 train, 12 sample, 12
# analyze jobs; the Eq-Net's 3 train jobs on collect seed 1 are those of maze-gc-per-pair.yaml
# and replanning-maze-gc.yaml); about 1.5 h of one core on the fast path (a 10,000-step train
# job: about 8 minutes for either network, a 500-step sample job 1–2).
name: maze-gc-heldout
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
  - train.model:
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4,
                                      fourier_features: 8}}
      - {architecture: unet, unet: {model_dim: 16}}
parameters:
  collect.seed: {values: [1, 2]}
  train.train.seed: {values: [0, 1, 2]}
