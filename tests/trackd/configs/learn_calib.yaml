# expect: learn_calib.yaml:6: key 'learning.calibration': expected none, shift or linear
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
learning:
  enable: false
  output: learned.site
  calibration: histogram
