# expect: too_many_tags.yaml:5: key 'entities[0].tags': an entity wears 1..4 tags
sources: [{name: a, type: can, interface: can0}]
entities:
  - id: alice
    tags: [0x1, 0x2, 0x3, 0x4, 0x5]
