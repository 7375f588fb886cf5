# expect: collect.task.dwell_steps: must be in [0, 100], got -2
name: x
stages:
  collect: {kind: collect, count: 5, task: {kind: block_stack, dwell_steps: -2}}
