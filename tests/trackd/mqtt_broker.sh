# A mosquitto broker on a loopback port for the MQTT end-to-end tests (sourced; needs $tmp).
#   broker_check          exits 77 (skip) when mosquitto, its clients or python3 is missing
#   broker_start [PORT]   starts one (on PORT, else on a free port) and waits until it answers;
#                         sets $port and $bpid
broker=/usr/sbin/mosquitto
broker_check() {
  [ -x "$broker" ] && command -v mosquitto_sub >/dev/null 2>&1 && command -v mosquitto_pub >/dev/null 2>&1 ||
    { echo "SKIP: mosquitto, mosquitto_sub or mosquitto_pub missing"; exit 77; }
  command -v python3 >/dev/null 2>&1 || { echo "SKIP: python3 missing (free port)"; exit 77; }
}
broker_start() {
  chmod 755 "$tmp" # mosquitto started as root drops to its own user, which reads the config
  port=${1:-$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')}
  printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\n' "$port" >"$tmp/mosquitto.conf"
  chmod 644 "$tmp/mosquitto.conf"
  "$broker" -c "$tmp/mosquitto.conf" >>"$tmp/broker.log" 2>&1 &
  bpid=$!
  i=0
  until mosquitto_sub -h 127.0.0.1 -p "$port" -t probe -W 1 -C 1 >/dev/null 2>&1 || [ $? = 27 ]; do
    i=$((i + 1))
    [ $i -lt 50 ] || { echo "FAIL: broker did not start"; cat "$tmp/broker.log"; exit 1; }
    sleep 0.1
  done
}
