# expect: kinds.yaml:3: key 'output.kinds[1]': expected rt or smoothed
sources: [{name: a, type: can, interface: can0}]
output: {kinds: [rt, raw]}
