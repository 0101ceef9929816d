# expect: device_null.yaml:2: key 'sources[0].device': /dev/null is not a serial port
sources: [{name: a, type: serial, device: /dev/null, adapter: sensniff, ap: 1}]
