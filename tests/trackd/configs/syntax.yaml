# expect: syntax error
sources: [ {name: a, type: serial
