# expect: body.yaml:5: key 'entities[0].tags[0].body': unknown body position 'elbow'
sources: [{name: a, type: can, interface: can0}]
entities:
  - id: alice
    tags: [{id: 0x11f4, body: elbow}]
