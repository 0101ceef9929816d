# expect: sock_addr.yaml:3: key 'output.socket.tcp_addr': expected an IPv4 address like 127.0.0.1, got 'localhost'
sources: [{name: a, type: can, interface: can0}]
output: {socket: {tcp_port: 2947, tcp_addr: localhost}}
