# The demo's second calibration (docs/demo.md, "How its settings were chosen"), still on collect
# seed 0 only, now over training seeds 0, 1 and 2: the first (demo-calibration.yaml) used one
# training seed and picked a pair at the edge of its targets. Here: the plain U-Net at 6,000
# steps, which fits beside the Eq-Net's 10,000 on the other core. The Fourier Eq-Net at 10,000
# steps on the same seeds is fast-path-equivalence.yaml's (docs/results/fast-path-equivalence.csv,
# the fast path's rows). Results: docs/results/demo-calibration-seeds.csv.
name: demo-calibration-seeds
stages:
  collect:
    kind: collect
    count: 50
    seed: 0
    task: {kind: maze, maze: {size: 5}}
  train:
    kind: train
    after: collect
    model: {architecture: unet, unet: {model_dim: 16}}
    diffusion: {form: continuous, prediction: noise}
    train: {steps: 6000, batch_size: 64, horizon: 64, skip: 8, learning_rate: 1.0e-3,
            ema_rate: 0.995, checkpoint_every: 1000, seed: 0}
  sample: {kind: sample, after: train, count: 200, steps: 500, temperature: 0.5, seed: 0}
parameters:
  train.train.seed: {values: [0, 1, 2]}
