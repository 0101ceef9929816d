# /etc/trackd/trackd.yaml: the configuration of the trackd Debian package (a conffile: your
# changes survive upgrades). Every key is described in /usr/share/doc/trackd/config.md, and
# /usr/share/doc/trackd/examples/trackd.yaml shows them all. Check a change with
#   trackd --check-config -c /etc/trackd/trackd.yaml
# then `systemctl restart trackd` (the package enables the unit but does not start it).

# The compiled site (track-site compile office.json -o /etc/trackd/office.site). Without a
# site trackd aggregates the sniffers' reports but tracks nobody.
# site: /etc/trackd/office.site

log:
  level: info

# Where the reports come from: one sniffer on USB here (trackd --list-ports, --list-adapters).
sources:
  - name: ap1
    type: serial
    device: /dev/ttyUSB0
    adapter: nrf
    ap: 1

# The people and assets, each with its tags.
entities:
  - id: alice
    tags: [0x11f4]

output:
  stdout: false                # under systemd the positions go to the socket, MQTT, the live map
  socket:
    path: /run/trackd/trackd.sock
  # mqtt:
  #   host: localhost

# The live map (docs/trackd.md, "Live map"): http://127.0.0.1:8080/ on this machine.
web:
  enable: false
  addr: 127.0.0.1              # 0.0.0.0 serves every interface: set a token then
  port: 8080
  # token: change-me           # required in the URL: http://gateway:8080/?token=change-me
