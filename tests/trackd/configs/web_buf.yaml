# expect: web_buf.yaml:3: key 'web.client_buf'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, client_buf: 1024}
