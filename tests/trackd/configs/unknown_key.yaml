# expect: unknown_key.yaml:3: unknown key 'colour'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
colour: blue
