# expect: learn_site.yaml:4: key 'learning.enable': learning needs a site
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  enable: true
  output: learned.site
