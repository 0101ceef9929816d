# expect: aps_per_tag.yaml:3: key 'aggregator.aps_per_tag'
sources: [{name: a, type: can, interface: can0}]
aggregator: {aps_per_tag: 0}
