# expect: mqtt_backoff.yaml:3: key 'output.mqtt.backoff_max': backoff_max (2 s) is shorter than backoff_min (5 s)
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {host: b, backoff_min: 5, backoff_max: 2}}
