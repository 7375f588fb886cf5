# sweep compdiffuser-schedule as submitted, from docs/sweeps/compdiffuser-schedule.yaml
# regenerate: stitchlab sweep submit docs/sweeps/compdiffuser-schedule.yaml
# CompDiffuser's released sampler and training on the calibration dataset (collect seed 0,
# training seed 0), against the paper's parallel inference (docs/replanning.md, "CompDiffuser's
# calibration"). The released point-maze planner steps its chunks one after another within each
# denoising step, each reading its predecessor's overlap already stepped
# (sample.chunk_schedule: interleaved), and trains with the window's own endpoint inpainted in
# about 40 % of the sides (train.inpaint_endpoint_conditions, on the half of the sides that
# train.endpoint_conditions gives the endpoint repeated). 2 networks × 2 schedules, the start and
# the goal inpainted and repeated as the outer neighbours. Everything else is
# compdiffuser-calibration.yaml's: the Fourier U-Net in 5 chunks of 32 states overlapping by 8,
# skip 4, 10,000 steps, 100 sampler steps. The paper's CompDiffuser predicts the clean sample
# (its Table "compdiffuser_params"), though its text finds that clean prediction never
# completed the maze with its other planners; each network is also trained on the noise target
# (train.diffusion.prediction), that of the paper's navigation planners.
# Cost: a train job about 8 minutes of one core; a sample job one to two minutes.
name: compdiffuser-schedule
stages:
  collect:
    kind: collect
    task: {kind: maze, maze: {size: 5}}
    count: 50
    seed: 0
  train:
    kind: train
    after: collect
    priority: 20
    model: {architecture: unet, unet: {model_dim: 16, fourier_features: 8}, neighbour_overlap: 8}
    diffusion: {form: continuous, prediction: clean}
    train: {steps: 10000, batch_size: 64, learning_rate: 1.0e-3, ema_rate: 0.995,
            horizon: 32, skip: 4, free_start: true, endpoint_conditions: 0.5, seed: 0}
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
parameters:
  train.diffusion.prediction: {values: [clean, noise]}
  train.train.inpaint_endpoint_conditions: {values: [false, true]}
  sample.chunk_schedule: {values: [parallel, interleaved]}
