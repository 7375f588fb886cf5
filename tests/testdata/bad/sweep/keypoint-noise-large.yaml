# expect: collect.task.keypoint_noise: must be a finite number in [0, 0.01], got 0.5
name: x
stages:
  collect: {kind: collect, count: 5, task: {kind: well_plate, keypoint_noise: 0.5}}
