# expect: combine.yaml:3: key 'aggregator.combine': expected mean or max_per_packet
sources: [{name: a, type: can, interface: can0}]
aggregator: {combine: median}
