# expect: missing.yaml:3: key 'sources[0].device': required key missing
sources:
  - name: a
    type: serial
    adapter: ti
    ap: 3
