# expect: learn_resume.yaml:5: key 'learning.resume': expected true or false
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  enable: true
  resume: sometimes
  output: learned.site
