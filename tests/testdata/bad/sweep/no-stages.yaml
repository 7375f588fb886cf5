# expect: stages: required
name: x
