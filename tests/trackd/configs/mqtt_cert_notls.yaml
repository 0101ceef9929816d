# expect: mqtt_cert_notls.yaml:3: key 'output.mqtt.certfile': a client certificate needs TLS: give cafile or capath
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {host: b, certfile: /etc/c.pem, keyfile: /etc/c.key}}
