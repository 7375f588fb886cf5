# expect: malformed YAML: end of map flow not found
name: x
stages: {probe: {kind: probe
