# expect: collect.count: expected an integer in [-2147483648, 2147483647], got the string "50"
name: x
stages:
  collect: {kind: collect, count: "50", task: {kind: maze, maze: {size: 5}}}
