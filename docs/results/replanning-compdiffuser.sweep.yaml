# sweep replanning-compdiffuser as submitted, from docs/sweeps/replanning-compdiffuser.yaml
# regenerate: stitchlab sweep submit docs/sweeps/replanning-compdiffuser.yaml
# replanning.yaml's CompDiffuser column rerun on the loss that draws a chunk's neighbours apart
# from its own noise (docs/replanning.md, "The comparison"): Maze 5×5, held-out collect seed 1,
# training seeds 0–2, the paper's form (parallel chunks, clean prediction). Its jobs are
# replanning.yaml's CompDiffuser jobs spec for spec, and the table of docs/replanning.md takes
# its CompDiffuser column from this file's results. None of the released code's variants
# (compdiffuser-schedule.yaml, collect seed 0) grounded, so none is carried here. analyze_stitched
# measures the field over a stitched plan of the 5 chunks, through the neighbour conditioning
# (analysis.chunks), beside the field of one chunk standing alone (analyze).
# Cost: a train job about 8 minutes of one core, a sample job one to two minutes.
name: replanning-compdiffuser
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 1
  train:
    kind: train
    after: collect
    priority: 20
    model: {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
    diffusion: {form: continuous, prediction: clean}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 32, skip: 4, free_start: true}
  sample:
    kind: sample
    after: train
    priority: 20
    count: 200
    steps: 100
    temperature: 0.5
    chunks: 5
  analyze:
    kind: analyze
    after: train
    priority: 20
    receptive_field: true
    shift_equivariance: true
    samples: 16
    steps: 50
  analyze_stitched:
    kind: analyze
    after: train
    priority: 20
    receptive_field: true
    samples: 16
    steps: 50
    chunks: 5
parameters:
  train.train.seed: {values: [0, 1, 2]}
