# expect: stages: needs at least one stage
name: x
stages: {}
