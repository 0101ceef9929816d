# trackd config for the flat_ble recording (examples/flat_ble/README.md): one entity wearing
# the dataset's tag (id 1, a short address). The source is given by --replay; e.g.
#   trackd -c examples/flat_ble/flat.yaml --site examples/flat_ble/flat_survey.json \
#          --replay examples/flat_ble/data/robot.csv
sources:
  - name: replay
    type: replay
    path: data/robot.csv
aggregator:
  window: 1.0
entities:
  - id: tag
    tags: [0x0001]
silence_timeout: 30
output:
  stdout: true
log:
  level: warning
