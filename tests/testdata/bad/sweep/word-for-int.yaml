# expect: collect.count: expected an integer in [-2147483648, 2147483647], got 'fifty'
name: x
stages:
  collect: {kind: collect, count: fifty, task: {kind: maze, maze: {size: 5}}}
