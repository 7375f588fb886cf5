# expect: train.after: a train stage needs a collect stage
name: x
stages:
  train: {kind: train, model: {architecture: eqnet}, train: {steps: 10}}
