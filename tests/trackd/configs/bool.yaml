# expect: bool.yaml:3: key 'output.stdout': expected true or false
sources: [{name: a, type: can, interface: can0}]
output: {stdout: maybe}
