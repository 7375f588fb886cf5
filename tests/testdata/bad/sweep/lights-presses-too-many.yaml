# expect: collect.task.presses: must be in [0, 16], got 17
name: x
stages:
  collect: {kind: collect, count: 5, task: {kind: lights, presses: 17}}
