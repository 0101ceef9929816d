# expect-ok
site: office.site   # never read: run_config_errors.sh passes --site, which overrides it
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
learning:
  enable: true
  output: learned.site
  every: 600
  mode: blocking
  min_measurements: 100
  max_measurements: 1000
  chunk: 60
  holdback_every: 3
  min_gain: 0.05
  calibration: linear
  iterations: 5
