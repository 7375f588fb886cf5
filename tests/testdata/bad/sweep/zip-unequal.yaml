# expect: zip[0]: lists must have equal lengths, got p.steps: 3, p.sleep_seconds: 2
name: x
stages:
  p: {kind: probe}
zip:
  - p.steps: [1, 2, 3]
    p.sleep_seconds: [0.1, 0.2]
