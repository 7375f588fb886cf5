# expect: collect.count: expected an integer in [-2147483648, 2147483647], got '99999999999999999999'
name: x
stages:
  collect: {kind: collect, count: 99999999999999999999, task: {kind: maze, maze: {size: 5}}}
