# expect: stages: stage name '9lives' is not an identifier (letters, digits, _ and -, starting with a letter or _)
name: x
stages:
  9lives: {kind: probe}
