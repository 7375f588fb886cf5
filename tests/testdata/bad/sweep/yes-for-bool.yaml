# expect: sample.goal_conditioned: expected true or false, got 'yes'
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  train: {kind: train, after: collect, model: {architecture: eqnet}, train: {steps: 10}}
  sample: {kind: sample, after: train, count: 5, goal_conditioned: yes}
