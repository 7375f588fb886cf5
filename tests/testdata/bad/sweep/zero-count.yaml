# expect: collect.count: must be in [1, 1000000], got 0
name: x
stages:
  collect: {kind: collect, count: 0, task: {kind: maze, maze: {size: 5}}}
