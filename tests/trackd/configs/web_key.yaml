# expect: web_key.yaml:3: key 'web': unknown key 'listen'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, listen: 8080}
