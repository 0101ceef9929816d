# expect: mqtt_node_id.yaml:3: key 'output.mqtt.node_id': 'hall 1' is not a valid node id
sources: [{name: a, type: can, interface: can0}]
output: {mqtt: {host: b, node_id: hall 1}}
