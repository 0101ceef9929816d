# expect: web_root.yaml:3: key 'web.root': /nonexistent-www has no index.html
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, root: /nonexistent-www}
