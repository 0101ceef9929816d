# expect: bad_name.yaml:2: key 'sources[0].name': 'port 0' is not a valid name
sources: [{name: 'port 0', type: can, interface: can0}]
