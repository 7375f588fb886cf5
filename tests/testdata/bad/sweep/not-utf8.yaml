# expect: not UTF-8 text (byte 0xff)
name: cafÿ
stages:
  p: {kind: probe}
