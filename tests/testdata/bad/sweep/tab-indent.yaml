# expect: malformed YAML: illegal map value
name: x
stages:
	probe: {kind: probe}
