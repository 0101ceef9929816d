# expect: two_stdin.yaml:4: key 'sources[1]': at most one stdin source
sources:
  - {name: a, type: stdin, adapter: nrf, ap: 2}
  - {name: b, type: stdin, adapter: nrf, ap: 2}
