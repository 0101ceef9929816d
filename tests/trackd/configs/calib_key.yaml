# expect: calib_key.yaml:4: key 'calibration': unknown key 'state'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
calibration:
  state: /var/lib/trackd
