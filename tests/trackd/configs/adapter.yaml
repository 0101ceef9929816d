# expect: adapter.yaml:2: key 'sources[0].adapter': unknown adapter 'telepathy'
sources: [{name: a, type: stdin, adapter: telepathy}]
