# expect: dup_source.yaml:4: key 'sources[1].name': source name 'a' is used twice
sources:
  - {name: a, type: can, interface: can0}
  - {name: a, type: can, interface: can1}
