# trackd example configuration: every key, with its default where it has one.
# Reference: docs/config.md. Validate with: trackd --check-config -c /etc/trackd/trackd.yaml
# Relative paths are relative to this file's directory.

# Compiled site file (track-site compile office.json -o office.site). Without a site,
# trackd aggregates and prints measurements (--measurements) but tracks nobody.
site: /etc/trackd/office.site

log:
  level: info                  # error | warning | info | debug

# Where the reports come from; several at once. Names appear in logs and captures.
sources:
  # A sniffer on USB. Prefer the stable /dev/serial/by-id name (trackd --list-ports).
  - name: ap11
    type: serial
    device: /dev/serial/by-id/usb-Nordic_Semiconductor_nRF52_USB_Product_0123456789-if00
    adapter: nrf               # trackd --list-adapters
    ap: 11                     # this sniffer is AP 11 of the site (its protocol does not say)
    channel: 15                # sent to the sniffer at start (nrf, sensniff); 0 = leave alone
  # Or by USB id (libserialport enumeration), found again after a replug:
  # - {name: ap13, type: serial, usb: "1915:154b:ABCDEF012345", adapter: nrf, ap: 13}
  - name: ap12
    type: serial
    device: /dev/ttyUSB0
    adapter: sensniff
    baud: 460800               # default: the adapter's (sensniff 460800, ti 921600, xbee 9600)
    framing: 8N1
    ap: 12
  # Ceiling nodes daisy-chained on one RS-485 line: the protocol names each node (no ap:).
  - name: nodes
    type: serial
    device: /dev/ttyAMA0
    adapter: node
    baud: 115200
  # Ceiling nodes on a CAN bus (SocketCAN; the adapter is always candump).
  - name: can0
    type: can
    interface: can0
  # The raw reports of other gateways through a broker (docs/trackd.md "Several gateways").
  # - name: gateways
  #   type: mqtt
  #   host: 192.168.1.10
  #   port: 1883
  #   topic: trackd/raw/+      # every gateway; one shard of sharded edges: trackd/raw/+/2
  #   clock: map               # or synced: the gateways' clocks are ours (NTP/PTP)
  #   silent_after: 5          # seconds before a gateway is logged silent
  #   shard: {index: 0, count: 1}
  #   qos: 0
  #   keepalive: 15
  #   username: trackd         # password: secret; cafile: ... enables TLS; client_id: ...
  # A capture replayed at real speed together with the live sources (speed: fast, the
  # virtual clock, is only allowed when the capture is the only source).
  # - name: replay
  #   type: replay
  #   path: walk.trkcap
  #   speed: real              # fast | real | a factor such as 2.5
  # Raw sniffer bytes on standard input (ser2net, socat, a pipe):
  # - name: in
  #   type: stdin
  #   adapter: nrf
  #   ap: 13

aggregator:
  window: 1.0                  # seconds per measurement (the tracker's update interval)
  grace: 0.3                   # seconds a window stays open for late frames
  duplicate_horizon: 2.0       # the same (tag, seq) heard by one AP within this is one packet
  combine: mean                # or max_per_packet: several receivers of one AP, strongest copy
  packet_gap: 0.005            # max_per_packet: copies without seq this close are one packet

# People and assets. Each wears 1..4 tags; short addresses as 0x1234, extended ones as
# 00:12:4b:00:01:02:03:04. body: where the tag is worn, for body-shadow compensation
# (chest, back, right_wrist, left_wrist, hand, custom); offset: calibration offset [dB].
entities:
  - id: alice
    tags: [0x11f4]
  - id: bob
    tags:
      - {id: 0x2201, body: chest}
      - {id: 0x2202, body: back, offset: 1.5}
      - {id: 0x2203, body: left_wrist}
  - id: forklift-3
    tags: ["00:12:4b:00:01:02:03:04"]

# Tags not listed above: tracked as entities "tag-0x1234" when track is true, at most max
# at once (a flood of new ids cannot exhaust memory).
unknown_tags:
  track: false
  max: 16

silence_timeout: 30            # seconds without a frame before an entity's tracker is dropped
memory_max: 512                # MiB: --check-config refuses settings that could need more (docs/config.md "Memory")

tracker:
  max_paths: 100               # MP, paths kept per update
  lag: 9                       # L, smoothing delay in updates
  strongest: 10                # per tag, the N strongest readings (the seed's rule)
  nearest: 5                   # ... and the N APs the map puts strongest at the track's position
  start_levels: 5              # robust start circles
  start_spacing: 1.0           # metres between them
  restart_gap: 10              # seconds of silence that restart a track
  gate_mse: 0                  # drop candidates above this update MSE [dB^2]; 0 = off
  missing_rss: -100            # dBm used where the radio map expects nothing
  rss_sigma: 14                # dB, RSS noise of one reading in the cost (docs/tracker.md)
  rss_sigma_auto: true         # the sigma follows the readings (1.5 x RMS difference, 2 dB..rss_sigma)
  rss_norm: sum                # sum | sqrt | mean: how the RSS term grows with the readings heard
  rss_clip: 3                  # sigmas: a wild reading costs no more than this (0 = no clipping)
  rss_min: -120                # dBm: readings below or above [rss_min, rss_max] are dropped
  rss_max: 10
  rss_span: 0                  # dB: only readings within this of the strongest; 0 = all
  motion_sigma: 1.0            # m: deviation from constant velocity per step; 0 = no motion term
  motion_persistence: 1.0      # 1 = constant velocity, 0 = no velocity
  soft_rt: true                # RT = cost-weighted mean of the kept paths (on the grid)
  soft_smoothed: true          # the same for the smoothed output
  body_model: none             # body-shadow compensation: none | ou (eq. 3.8) | table (eq. 3.9)
  body_comp: 6                 # dB, the eq. 3.8 range (ou)

output:
  stdout: true                 # JSON lines on standard output (docs/output-format.md)
  kinds: [rt, smoothed]        # which positions are published
  measurements: false          # also MEASUREMENT objects (debugging)
  stdout_buffer: 1048576       # bytes waiting for a slow stdout reader; when full, new lines are dropped (counted)
  exit_wait: 1                 # seconds each output may wait for a slow reader at SIGTERM
  # pcap: /var/lib/trackd/frames.pcapng   # every decoded frame as pcapng (Wireshark); --pcap
  socket:
    path: /run/trackd/trackd.sock   # gpsd-style JSON stream with a VERSION banner
    tcp_port: 0                # TCP port for the same stream, 0 = none
    # tcp_addr: 127.0.0.1      # IPv4 address to listen on (default loopback; needs tcp_port)
    max_clients: 16            # clients at once (1..64); more are accepted and closed
    client_buf: 65536          # bytes buffered per client before a slow one is dropped
  # mqtt:
  #   host: localhost
  #   port: 1883
  #   prefix: trackd           # topics trackd/<entity>/...
  #   username: trackd
  #   password: secret         # needs username
  #   cafile: /etc/ssl/certs/ca-certificates.crt   # enables TLS
  #   capath: /etc/ssl/certs   # directory of CA certificates; also enables TLS
  #   certfile: /etc/trackd/client.crt   # TLS client certificate (PEM); needs keyfile and TLS
  #   keyfile: /etc/trackd/client.key
  #   discovery: true          # Home Assistant discovery (device_tracker per entity)
  #   node_id: trackd          # gateway id in discovery topics and unique ids (A-Z a-z 0-9 _ -)
  #   client_id: trackd-trackd # MQTT client id, default trackd-<node_id>; unique per broker
  #   qos: 0                   # QoS of state, attributes and tag messages (0 or 1)
  #   keepalive: 15            # seconds (5..65535); a hung broker is noticed within 1.5 x this
  #   persistent: false        # true: persistent session, unacknowledged QoS 1 messages are resent
  #   queue_max: 256           # messages held while the broker is away (newest per topic; oldest dropped)
  #   backoff_min: 1           # seconds before the first reconnect attempt ...
  #   backoff_max: 15          # ... doubling up to this (each wait jittered to [d/2, d])
  #   raw_reports:             # edge gateway: every decoded frame to <prefix>/raw/<gateway> (docs/mqtt.md)
  #     gateway: gw-east       # gateway id, default node_id (A-Z a-z 0-9 _ -)
  #     batch: 0.1             # seconds a message waits for more reports (keep below the tracker's grace)
  #     shards: 1              # n > 1: <prefix>/raw/<gateway>/<shard of the tag>
  #     qos: 0

# Record every byte read into a capture file (docs/capture-format.md), for replay later.
# record: /var/lib/trackd/session.trkcap

# Re-learn the radio map from the people walking around (docs/learning.md): every tag is
# self-calibrated, and every hour the map is learned again from the collected walks; a
# learned map replaces the live one only if it fits held-back data at least min_gain better.
learning:
  enable: false
  output: /var/lib/trackd/learned.site   # written crash-safely on a switch (+ .prev)
  every: 3600                  # seconds between re-learns
  mode: thread                 # thread (keeps reading while learning) or blocking
  min_measurements: 300        # training measurements needed
  max_measurements: 36000      # measurements kept, oldest dropped (~1 KiB each)
  chunk: 120                   # seconds per train/held-back chunk
  holdback_every: 5            # every 5th chunk validates
  min_gain: 0.02               # held-back score must drop by 2 %
  max_offset: 24               # dB; a map with a larger (room, AP) offset is not used (0 = off)
  max_mean_offset: 0           # dB; > 0 rejects maps whose offsets average more (off)
  calibration: shift           # none, shift (eq. 4.6) or linear
  iterations: 10
  zone: 4                      # m; cells outside any room are learned in squares this big (0 = off)

# Per-tag calibration from the first windows (docs/learning.md, "Fast calibration"): each
# tag's offset against the map is estimated with its position and applied; kept across
# restarts in state_dir. Without it (mode none) a map far off the readings is still reported.
calibration:
  mode: joint                  # none or joint
  # state_dir: /var/lib/trackd # tagcal.state there (the unit's StateDirectory; must exist)
  warn_offset: 10              # dB: warn when a tag reads this far off the map ...
  warn_windows: 10             # ... after this many windows
  save_every: 60               # seconds between state writes while it changes
  # sensitivity: -95           # dBm: the receivers' sensitivity (readings near it are biased)
  # node_reports: true         # frames from the site's nodes (tag = AP id) fit each AP's
  # node_fit_every: 60         #   level and slope; not with learning.enable yet

# The live map in the browser (docs/trackd.md, "Live map"): the floor plan with everyone's
# position, streamed over Server-Sent Events. Off by default; loopback only by default.
web:
  enable: false
  addr: 127.0.0.1              # IPv4 address; 0.0.0.0 = every interface (set a token then)
  port: 8080                   # 0 = any free port (logged)
  # token: change-me           # /site.json, /events, /stats need it: open http://host:8080/?token=change-me
  # root: /usr/share/trackd/www   # the page's directory; found next to the binary when unset
  max_clients: 8               # browsers streaming at once (1..32); one more gets 503
  client_buf: 65536            # bytes buffered per browser; when full its new events are dropped (counted)
