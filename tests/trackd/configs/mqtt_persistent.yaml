# expect: mqtt_persistent.yaml:3: key 'output.mqtt.persistent'
sources: [{name: a, type: stdin, adapter: sensniff, ap: 1}]
output: {mqtt: {host: 127.0.0.1, persistent: maybe}}
