# expect: learn_key.yaml:4: key 'learning': unknown key 'period'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  period: 60
