# expect: exit_wait.yaml:3: key 'output.exit_wait'
sources: [{name: a, type: stdin, adapter: sensniff, ap: 1}]
output: {exit_wait: 31}
