# Configuration of the replay regression tests (tests/trackd/run_replay.sh). The site is
# given on the command line (--site), compiled from tests/trackd/site.json at build time;
# the sources come from each capture (--replay).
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
output:
  stdout: true
  measurements: true
log:
  level: warning
