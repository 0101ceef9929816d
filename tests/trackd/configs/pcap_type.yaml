# expect: pcap_type.yaml:3: key 'output.pcap'
sources: [{name: a, type: can, interface: can0}]
output: {pcap: [a, b]}
