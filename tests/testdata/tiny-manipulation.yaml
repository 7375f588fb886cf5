# A seconds-long study of the manipulation tasks for the runner tests: Block-Stack (plans start
# at the gripper's home) and Didactic (start above A and goal above B inpainted), toy sizes.
name: tiny-manipulation
stages:
  collect: {kind: collect, count: 3, seed: 0, task: {kind: block_stack}}
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 16, depth: 2, kernel_expansion_rate: 1}}
    diffusion: {prediction: clean}
    train: {steps: 20, batch_size: 8, horizon: 32, skip: 8, learning_rate: 1.0e-3,
            ema_rate: 0.9, checkpoint_every: 20}
  sample: {kind: sample, after: train, count: 4, steps: 5}
zip:
  - collect.task: [{kind: block_stack}, {kind: didactic}]
    sample.goal_conditioned: [false, true]
