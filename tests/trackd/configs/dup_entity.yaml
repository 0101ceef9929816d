# expect: dup_entity.yaml:5: key 'entities[1].id': entity id 'alice' is used twice
sources: [{name: a, type: can, interface: can0}]
entities:
  - {id: alice, tags: [0x1]}
  - {id: alice, tags: [0x2]}
