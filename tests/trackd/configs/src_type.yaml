# expect: src_type.yaml:2: key 'sources[0].type': expected serial, can, stdin, replay or mqtt, got 'usb'
sources: [{name: a, type: usb}]
