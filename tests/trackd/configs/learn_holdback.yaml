# expect: learn_holdback.yaml:4: key 'learning.holdback_every'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  holdback_every: 1
