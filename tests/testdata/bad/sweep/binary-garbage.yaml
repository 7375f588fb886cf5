# expect: stages: expected a map of stage name to stage, got a scalar
name: x
stages:  {[
