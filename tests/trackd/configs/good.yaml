# expect-ok
site: ../site-placeholder.site
sources:
  - {name: port0, type: serial, device: /dev/ttyACM0, adapter: sensniff, ap: 11}
  - {name: can0, type: can, interface: can0}
  - {name: in, type: stdin, adapter: nrf, ap: 12}
entities:
  - id: alice
    tags: [0x11f4]
  - id: bob
    tags: [{id: 0x2201, body: chest}, {id: '00:12:4b:00:01:02:03:04', body: back}]
unknown_tags: {track: true, max: 8}
