# expect: collect.sede: unknown field 'sede' of CollectConfig (valid: kind, after, priority, max_attempts, task, count, seed)
name: x
stages:
  collect: {kind: collect, count: 10, sede: 3, task: {kind: maze, maze: {size: 5}}}
