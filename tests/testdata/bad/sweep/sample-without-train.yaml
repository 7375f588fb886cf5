# expect: sample.after: this stage needs a train stage
name: x
stages:
  collect: {kind: collect, count: 10, task: {kind: maze, maze: {size: 5}}}
  sample: {kind: sample, after: collect, count: 5}
