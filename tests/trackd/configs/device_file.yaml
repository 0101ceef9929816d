# expect: device_file.yaml:2: key 'sources[0].device': /etc/passwd is not a serial port
sources: [{name: a, type: serial, device: /etc/passwd, adapter: sensniff, ap: 1}]
