# expect: web_clients.yaml:3: key 'web.max_clients'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, max_clients: 33}
