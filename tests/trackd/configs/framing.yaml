# expect: framing.yaml:2: key 'sources[0].framing': expected data bits
sources: [{name: a, type: serial, device: /dev/ttyS0, adapter: ti, ap: 3, framing: 9X1}]
