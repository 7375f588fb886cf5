# sweep eqnet-grounding as submitted, from docs/sweeps/eqnet-grounding.yaml
# regenerate: stitchlab sweep submit docs/sweeps/eqnet-grounding.yaml
# partial: exported 2026-12-22 while the 15-block trial trained; its jobs are not in the CSV yet
# Calibration: the paper's own Eq-Net (no Fourier features) grounded on Maze 5×5 (issue target:
# ≥ 90 % completion and ≥ 50 % novel and complete over three seeds). At the comparison's 10,000
# steps the 64-channel, 6-block Eq-Net completes 4 % of its plans (docs/reproduction.md, "Maze
# 5×5, architecture comparison"); its plans follow corridors and die at turns. This file tries the
# three levers the paper's setup has and the CPU-scale default lacks, on collect seed 0 only (the
# calibration dataset) and training seed 0:
#   - a learning-rate warm-up (train.warmup_steps 1,000, then the cosine decay);
#   - a longer budget: 30,000 steps, with a snapshot every 5,000 (train.snapshot_every) sampled
#     at 10,000, 20,000 and 30,000 (sample.checkpoint_step), so one run per network gives the
#     budget curve;
#   - the paper's width (128 channels, at 6 blocks) and depth (15 blocks at KER 10: blocks of
#     kernel 3 × 10 and 5 × 7, two convolutions each, a receptive field of 97 states, so it plans
#     128 states at skip 4, the paper's 97/128; the 6-block KER 4 network's field is 49 of its 64
#     states at skip 8). Both horizons span the same 512 environment steps.
# The configuration that reaches the target is then reported on held-out data:
#   stitchlab sweep submit docs/sweeps/eqnet-grounding.yaml --set collect.seed=1 \
#     --set 'parameters.train.train.seed={values: [0, 1, 2]}'
# Cost (fast path, one thread per job): the 6-block 64-channel network trains at about 20 steps/s
# (25 minutes for 30,000 steps); a step of the wider one costs about 4× its FLOPs, of the deeper
# one about 5× (2.5× the blocks on twice the plan length). About 4.5 hours of one core in all, not
# run yet; sampling 200 plans of 500 DDPM steps takes under a minute.
name: eqnet-grounding
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: eqnet}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 30000, batch_size: 64, learning_rate: 1.0e-3, warmup_steps: 1000,
            ema_rate: 0.995, horizon: 64, skip: 8, snapshot_every: 5000}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 500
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
      - {architecture: eqnet, eqnet: {channels: 64, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: eqnet, eqnet: {channels: 128, depth: 6, kernel_expansion_rate: 4}}
      - {architecture: eqnet, eqnet: {channels: 64, depth: 15, kernel_expansion_rate: 10}}
    train.train.horizon: [64, 64, 128]
    train.train.skip: [8, 8, 4]
parameters:
  sample.checkpoint_step: {values: [10000, 20000, 30000]}
  train.train.seed: {values: [0]}
