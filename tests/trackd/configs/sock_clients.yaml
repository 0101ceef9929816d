# expect: sock_clients.yaml:3: key 'output.socket.max_clients'
sources: [{name: a, type: can, interface: can0}]
output: {socket: {path: /tmp/x.sock, max_clients: 65}}
