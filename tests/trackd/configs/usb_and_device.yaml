# expect: usb_and_device.yaml:2: key 'sources[0].usb': give either device or usb
sources: [{name: d, type: serial, usb: '1915:154b', device: /dev/ttyACM0, adapter: nrf, ap: 3}]
