# expect: sock_addr_port.yaml:3: key 'output.socket.tcp_addr': tcp_addr needs tcp_port
sources: [{name: a, type: can, interface: can0}]
output: {socket: {path: /tmp/x.sock, tcp_addr: 127.0.0.1}}
