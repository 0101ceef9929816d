# expect: learn_every.yaml:4: key 'learning.every': expected a value in [10, 604800], got 1
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  every: 1
