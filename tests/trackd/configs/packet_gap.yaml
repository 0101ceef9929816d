# expect: packet_gap.yaml:3: key 'aggregator.packet_gap'
sources: [{name: a, type: can, interface: can0}]
aggregator: {combine: max_per_packet, packet_gap: 0.5}
