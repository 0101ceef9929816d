# expect: src_type.yaml:2: key 'sources[0].type': expected serial, can, stdin or replay, got 'usb'
sources: [{name: a, type: usb}]
