# sweep compdiffuser-budget as submitted, from docs/sweeps/compdiffuser-budget.yaml
# regenerate: stitchlab sweep submit docs/sweeps/compdiffuser-budget.yaml
# CompDiffuser's training budget, on collect seed 0 (the calibration dataset). At 10,000 steps
# compdiffuser-calibration.yaml completes none of its plans with either endpoint handling or
# any fraction of endpoint-conditioned windows; this file asks whether the chunk network is
# simply undertrained: its trial with train.endpoint_conditions 0.25, trained to 30,000 steps
# with a snapshot every 10,000 (train.snapshot_every), each snapshot sampled both ways of
# sample.chunk_endpoints (sample.checkpoint_step). Everything else is replanning.yaml's
# CompDiffuser: the Fourier U-Net in 5 chunks of 32 states overlapping by 8, skip 4, clean
# prediction, 100 sampler steps, training seed 0.
# Cost: the train job about 45 minutes of one core beside another job; 6 sample jobs of about a
# minute, one analyze job (of the final weights) of less.
name: compdiffuser-budget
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
    train: {steps: 30000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 32, skip: 4, free_start: true, endpoint_conditions: 0.25, seed: 0,
            snapshot_every: 10000}
    priority: 20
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
  sample.checkpoint_step: {values: [10000, 20000, 30000]}
  sample.chunk_endpoints: {values: [inpaint_and_condition, condition]}
