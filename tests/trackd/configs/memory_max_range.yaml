# expect: memory_max_range.yaml:3: key 'memory_max'
sources: [{name: a, type: stdin, adapter: sensniff, ap: 1}]
memory_max: 8
