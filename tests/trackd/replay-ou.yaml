# Variant of replay.yaml for the regression (tests/trackd/variants): the same entities with
# body-shadow compensation, over/under model (seed eq. 3.8). Expected files: <capture>.ou.chk.
# The site is given on the command line (--site), the sources by each capture (--replay).
sources:
  - name: replay
    type: replay
    path: captures/sensniff.trkcap
aggregator:
  window: 1.0
  grace: 0.3
entities:
  - id: alice
    tags: [0x11f4]
  - id: bob
    tags:
      - {id: 0x2201, body: chest}
      - {id: 0x2202, body: back}
      - {id: 0x2203, body: left_wrist}
  - id: carol
    tags: [0x3301]
silence_timeout: 5
tracker:
  max_paths: 100
  lag: 4
  body_model: ou
  body_comp: 6
output:
  stdout: true
  measurements: true
log:
  level: warning
