# expect: tag_twice.yaml:7: key 'entities[1].tags[0]': tag 0x11f4 is already worn by 'alice'
sources: [{name: a, type: can, interface: can0}]
entities:
  - id: alice
    tags: [0x11f4]
  - id: bob
    tags: [0x11f4]
