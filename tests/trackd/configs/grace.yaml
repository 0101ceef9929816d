# expect: grace.yaml:3: key 'aggregator.grace': must be shorter than 3 windows
sources: [{name: a, type: can, interface: can0}]
aggregator: {window: 0.5, grace: 2}
