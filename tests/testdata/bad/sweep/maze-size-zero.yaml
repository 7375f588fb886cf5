# expect: collect.task.maze.size: must be in [2, 64] (0 = default 5), got -1
name: x
stages:
  collect: {kind: collect, count: 5, task: {kind: maze, maze: {size: -1}}}
