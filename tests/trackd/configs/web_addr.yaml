# expect: web_addr.yaml:3: key 'web.addr': expected an IPv4 address like 127.0.0.1, got 'localhost'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, addr: localhost}
