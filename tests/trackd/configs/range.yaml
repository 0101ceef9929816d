# expect: range.yaml:6: key 'sources[0].baud'
sources:
  - name: a
    type: serial
    device: /dev/ttyUSB0
    baud: 10
    adapter: ti
    ap: 3
