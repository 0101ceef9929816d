# tests/trackd/run_floors.sh: the stairs walk on examples/two-floor, trackd's defaults.
sources:
  - {name: log0, type: replay, path: stairs.trkcap}
entities:
  - {id: carol, tags: [0x1001]}
output:
  stdout: true
log:
  level: warning
