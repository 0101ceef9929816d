# test_trackd_emit: every publisher key set to a non-default value.
sources:
  - {name: in, type: stdin, adapter: csv}
output:
  kinds: [smoothed]
  pcap: out/frames.pcapng
  socket:
    path: /run/trackd/test.sock
    tcp_port: 2950
    tcp_addr: 127.0.0.2
    max_clients: 5
    client_buf: 8192
  mqtt:
    host: broker.example
    port: 8883
    username: gw
    password: secret
    cafile: /etc/ssl/ca.pem
    capath: /etc/ssl/certs
    certfile: /etc/trackd/client.pem
    keyfile: /etc/trackd/client.key
    node_id: gw-hall_1
    client_id: trackd-hall-1
    qos: 1
    keepalive: 30
    persistent: true
    queue_max: 1000
    backoff_min: 0.5
    backoff_max: 120
