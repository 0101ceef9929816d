# expect: mqtt_host.yaml:3: key 'output.mqtt.host': required key missing
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {port: 1883}}
