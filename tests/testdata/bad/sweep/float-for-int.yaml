# expect: collect.count: expected an integer in [-2147483648, 2147483647], got '2.5'
name: x
stages:
  collect: {kind: collect, count: 2.5, task: {kind: maze, maze: {size: 5}}}
