# expect: learn_output.yaml:4: key 'learning.enable': needs learning.output
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  enable: true
