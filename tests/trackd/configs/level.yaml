# expect: level.yaml:3: key 'log.level': expected error, warning, info or debug, got 'loud'
sources: [{name: a, type: can, interface: can0}]
log: {level: loud}
