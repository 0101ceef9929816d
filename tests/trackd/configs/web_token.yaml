# expect: web_token.yaml:3: key 'web.token': use letters, digits and -._~ only
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
web: {enable: true, token: "a b&c"}
