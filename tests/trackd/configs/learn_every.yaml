# expect: learn_every.yaml:4: key 'learning.every': expected a value in [1, 604800] s, got '0.5'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  every: 0.5
