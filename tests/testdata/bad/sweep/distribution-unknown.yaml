# expect: p.sleep_seconds: unknown distribution 'gaussian' (valid: uniform, log_uniform, int_uniform, choice)
name: x
stages:
  p: {kind: probe}
parameters:
  p.sleep_seconds: {distribution: gaussian, min: 0, max: 1}
random: {seed: 0, count: 2}
