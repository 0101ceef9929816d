# expect: calib_nodes_learn.yaml:4: key 'calibration.node_reports': cannot be combined with learning.enable yet
sources: [{name: a, type: stdin, adapter: nrf, ap: 2}]
calibration:
  node_reports: true
site: x.site
learning:
  enable: true
  output: learned.site
