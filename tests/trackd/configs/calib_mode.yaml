# expect: calib_mode.yaml:4: key 'calibration.mode': expected none or joint
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
calibration:
  mode: histogram
