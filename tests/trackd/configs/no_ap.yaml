# expect: no_ap.yaml:3: key 'sources[0]': adapter 'sensniff' does not say which AP heard a packet
sources:
  - {name: a, type: serial, device: /dev/ttyACM0, adapter: sensniff}
