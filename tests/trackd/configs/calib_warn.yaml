# expect: calib_warn.yaml:4: key 'calibration.warn_offset': expected a value in [1, 60] dB, got '0.5'
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
calibration:
  warn_offset: 0.5
