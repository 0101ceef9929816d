# expect: usb.yaml:2: key 'sources[0].usb': expected VID:PID
sources: [{name: d, type: serial, usb: 'nordic', adapter: nrf, ap: 3}]
