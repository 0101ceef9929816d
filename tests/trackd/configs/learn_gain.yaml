# expect: learn_gain.yaml:4: key 'learning.min_gain': expected a value in [0, 0.99], got '1.5'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  min_gain: 1.5
