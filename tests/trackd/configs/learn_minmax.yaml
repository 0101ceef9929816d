# expect: learn_minmax.yaml:5: key 'learning.min_measurements': must be below max_measurements (1000)
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  max_measurements: 1000
  min_measurements: 5000
