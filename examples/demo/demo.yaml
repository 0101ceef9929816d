# trackd configuration of `make demo` (scripts/demo.sh): the example office, three people,
# bob wearing three tags with body-shadow compensation. The site is given on the command
# line (--site, compiled by the demo from examples/office/office.json) and the sources come
# from the bundled capture (--replay office-demo.trkcap: 20 ceiling nodes on four adapters,
# sensniff, nrf, ti and the project's node protocol).
sources:
  - name: replay
    type: replay
    path: office-demo.trkcap
entities:
  - id: alice
    tags: [{id: 0x11f4, body: chest}]
  - id: bob
    tags:
      - {id: 0x2201, body: chest}
      - {id: 0x2202, body: back}
      - {id: 0x2203, body: left_wrist}
  - id: carol
    tags: [{id: 0x3301, body: hand}]
tracker:
  max_paths: 100
  lag: 9
  body_model: table
  # Body-worn tags under ceiling nodes: the links to far nodes run at a low elevation through
  # the wearer's torso and read several dB under the map, so readings more than 20 dB under
  # the tag's strongest are left out (docs/tracker.md, "Which readings"; measured on this
  # capture with the per-tag calibration on: 0.93 / 0.90 m RT / smoothed with it, 1.07 /
  # 1.12 m without; without the calibration 2.16 / 1.51 and 2.41 / 1.90 m).
  rss_span: 20
output:
  stdout: true
  kinds: [rt, smoothed]
log:
  level: info
