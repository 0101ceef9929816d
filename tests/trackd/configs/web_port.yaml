# expect: web_port.yaml:3: key 'web.port'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, port: 70000}
