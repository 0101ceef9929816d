# expect: stdout_buffer.yaml:3: key 'output.stdout_buffer': expected an integer in [65536, 1073741824] bytes, got '4096'
sources: [{name: a, type: stdin, adapter: sensniff, ap: 1}]
output: {stdout_buffer: 4096}
