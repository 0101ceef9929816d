# expect: learn_mode.yaml:4: key 'learning.mode': expected thread or blocking
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  mode: async
