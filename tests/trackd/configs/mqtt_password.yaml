# expect: mqtt_password.yaml:3: key 'output.mqtt.password': a password needs a username
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {host: b, password: x}}
