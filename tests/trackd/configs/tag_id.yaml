# expect: tag_id.yaml:5: key 'entities[0].tags[0]': '4596' is not a tag address
sources: [{name: a, type: can, interface: can0}]
entities:
  - id: alice
    tags: [4596]
