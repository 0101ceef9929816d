# expect: learn_same.yaml:5: key 'learning.output': must not be the site file itself
site: map.site
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  enable: true
  output: map.site
