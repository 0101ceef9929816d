# expect: mqtt_keypair.yaml:3: key 'output.mqtt.certfile': a TLS client certificate needs both certfile and keyfile
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {host: b, cafile: /etc/ca.pem, certfile: /etc/c.pem}}
