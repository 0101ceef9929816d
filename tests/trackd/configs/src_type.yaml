# expect: src_type.yaml:2: key 'sources[0].type': unknown source type 'usb'
sources: [{name: a, type: usb}]
