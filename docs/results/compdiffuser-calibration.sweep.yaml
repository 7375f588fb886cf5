# sweep compdiffuser-calibration as submitted, from docs/sweeps/compdiffuser-calibration.yaml
# regenerate: stitchlab sweep submit docs/sweeps/compdiffuser-calibration.yaml
# Calibration of CompDiffuser on collect seed 0 (the calibration dataset; replanning.yaml reports
# on collect seed 1, where its stitched plans complete none of 600 rollouts). Sampling gives the
# plan's first chunk the start repeated N times as its previous neighbour, and the last chunk the
# goal; trained on copies of each window's own moving first and last states only, the network
# never sees such a condition. train.endpoint_conditions trains a fraction of windows with
# their endpoint states repeated instead, each side drawn apart: 0 (replanning.yaml's), 0.25 and
# 0.5, training seed 0. Everything else is replanning.yaml's CompDiffuser (the Fourier U-Net in
# 5 chunks of 32 states overlapping by 8, skip 4, clean prediction, 100 sampler steps).
# Each network is sampled both ways of sample.chunk_endpoints: inpaint_and_condition
# (replanning.yaml's: the start inpainted clean as the first chunk's first state, which a network
# trained with free_start has never seen among noisy states) and condition (the start and goal
# only as the outer chunks' repeated neighbours, the paper's wording).
# Cost: a 10,000-step train job takes about 10 minutes of one core; a sample job about a minute.
name: compdiffuser-calibration
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    model: {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
    diffusion: {form: continuous, prediction: clean}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 32, skip: 4, free_start: true, seed: 0}
  sample:
    kind: sample
    after: train
    count: 200
    steps: 100
    temperature: 0.5
    chunks: 5
  analyze:
    kind: analyze
    after: train
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
parameters:
  train.train.endpoint_conditions: {values: [0, 0.25, 0.5]}
  sample.chunk_endpoints: {values: [inpaint_and_condition, condition]}
