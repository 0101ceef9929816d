# expect: mqtt_qos.yaml:3: key 'output.mqtt.qos'
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {host: b, qos: 2}}
