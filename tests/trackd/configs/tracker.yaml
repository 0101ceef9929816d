# expect: tracker.yaml:3: key 'tracker.max_paths': expected an integer
sources: [{name: a, type: can, interface: can0}]
tracker: {max_paths: 0}
