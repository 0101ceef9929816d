/* trkd_config_parse() on one malformed trackd.yaml per case (in memory): the status and the
 * exact message "name:line: key '...': what" for each section (sources, entities, tracker,
 * output, socket, MQTT, learning, log, aggregator); valid variants are accepted. The
 * script test trackd_config_errors covers the same through the binary for one file per error
 * class; this one reaches every range check of the parser. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "config.h"

#define SRC "sources:\n  - {name: in, type: stdin, adapter: nrf, ap: 12}\n"
#define ENT "entities:\n  - {id: a, tags: [0x1]}\n"
#define BASE SRC ENT

typedef struct cfg_case {
    const char *doc;
    trk_status_t st;
    const char *msg; /* after "t.yaml" */
} cfg_case_t;

static const cfg_case_t k_cases[] = {
    {BASE, TRK_OK, ""},
    {"sources: []\n" ENT, TRK_E_CONFIG,
     ":1: key 'sources': expected 1..32 sources"},
    {"sources:\n  - 5\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0]': expected a map, got a scalar"},
    {"sources:\n  - {type: stdin, adapter: nrf, ap: 1}\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0].name': required key missing"},
    {"sources:\n  - {name: x, type: pigeon, adapter: nrf, ap: 1}\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0].type': unknown source type 'pigeon' (serial, can, stdin, replay)"},
    {"sources:\n  - {name: x, type: stdin, adapter: morse, ap: 1}\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0].adapter': unknown adapter 'morse' (known: nrf, sensniff, ti, xbee, xbee2, node, candump, csv)"},
    {"sources:\n  - {name: x, type: stdin, adapter: nrf, ap: x}\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0].ap': expected an integer in [0, 4294967295], got 'x'"},
    {"sources:\n  - {name: x, type: stdin, adapter: nrf, ap: 1, channel: 27}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].channel': expected an integer in [0, 26], got '27'"},
    {"sources:\n  - {name: x, type: stdin, adapter: nrf, ap: 1, color: red}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0]': unknown key 'color'"},
    {"sources:\n  - {name: x, type: serial, usb: 'zz', adapter: nrf, ap: 1}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].usb': expected VID:PID or VID:PID:SERIAL in hex, like 1915:154b, got 'zz'"},
    {"sources:\n  - {name: x, type: serial, usb: '0000:6001', adapter: nrf, ap: 1}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].usb': expected VID:PID or VID:PID:SERIAL in hex, like 1915:154b, got '0000:6001'"},
    {"sources:\n  - {name: x, type: serial, usb: '0403:6001x', adapter: nrf, ap: 1}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].usb': expected VID:PID or VID:PID:SERIAL in hex, like 1915:154b, got '0403:6001x'"},
    {"sources:\n  - {name: x, type: serial, usb: '0403:6001:A1B2', adapter: nrf, ap: 1}\n" ENT,
     TRK_OK, ""},
    {"sources:\n  - {name: x, type: serial, usb: '0403:6001', device: /dev/ttyUSB0, adapter: nrf, "
     "ap: 1}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].usb': give either device or usb, not both"},
    {"sources:\n  - {name: x, type: serial, device: /dev/ttyUSB0, adapter: nrf, ap: 1, "
     "framing: 9N1}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].framing': expected data bits, parity, stop bits like 8N1, got '9N1'"},
    {"sources:\n  - {name: x, type: serial, device: /dev/ttyUSB0, adapter: nrf, ap: 1, "
     "framing: 8X1}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].framing': expected data bits, parity, stop bits like 8N1, got '8X1'"},
    {"sources:\n  - {name: x, type: serial, device: /dev/ttyUSB0, adapter: nrf, ap: 1, "
     "framing: 8N3}\n" ENT,
     TRK_E_CONFIG,
     ":2: key 'sources[0].framing': expected data bits, parity, stop bits like 8N1, got '8N3'"},
    {"sources:\n  - {name: x, type: serial, device: /dev/ttyUSB0, adapter: nrf, ap: 1, "
     "framing: 7E2}\n" ENT,
     TRK_OK, ""},
    {"sources:\n  - {name: x, type: replay, path: a.trkcap, speed: fast}\n" ENT, TRK_OK, ""},
    {"sources:\n  - {name: x, type: replay, path: a.trkcap, speed: real}\n" ENT, TRK_OK, ""},
    {"sources:\n  - {name: x, type: replay, path: a.trkcap, speed: 2.5}\n" ENT, TRK_OK, ""},
    {"sources:\n  - {name: x, type: replay, path: a.trkcap, speed: -1}\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0].speed': expected fast, real or a factor > 0"},
    {"sources:\n  - {name: x, type: replay, path: a.trkcap, speed: slow}\n" ENT, TRK_E_CONFIG,
     ":2: key 'sources[0].speed': expected a number, got 'slow'"},
    {SRC "entities: {a: 1}\n", TRK_E_CONFIG,
     ":3: key 'entities': expected a list, got a map"},
    {SRC "entities:\n  - 3\n", TRK_E_CONFIG,
     ":4: key 'entities[0]': expected a map, got a scalar"},
    {SRC "entities:\n  - {id: a, tags: [0x1], age: 3}\n", TRK_E_CONFIG,
     ":4: key 'entities[0]': unknown key 'age'"},
    {SRC "entities:\n  - {id: 'a b', tags: [0x1]}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].id': 'a b' is not a valid entity id (A-Z a-z 0-9 _ . : -)"},
    {SRC "entities:\n  - {id: a, tags: []}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].tags': an entity wears 1..4 tags"},
    {SRC "entities:\n  - {id: a, tags: [1, 2, 3, 4, 5, 6, 7, 8, 9]}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].tags': an entity wears 1..4 tags"},
    {SRC "entities:\n  - {id: a, tags: [{id: 1, size: 2}]}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].tags[0]': unknown key 'size'"},
    {SRC "entities:\n  - {id: a, tags: [{id: 1, body: knee}]}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].tags[0].body': unknown body position 'knee' (chest, back, right_wrist, left_wrist, hand, custom)"},
    {SRC "entities:\n  - {id: a, tags: [{id: 1, offset: 51}]}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].tags[0].offset': expected a value in [-50, 50] dB, got 51"},
    {SRC "entities:\n  - {id: a, tags: [{id: 1, offset: x}]}\n", TRK_E_CONFIG,
     ":4: key 'entities[0].tags[0].offset': expected a number, got 'x'"},
    {SRC "entities:\n  - {id: a, tags: [0x1]}\n  - {id: b, tags: [0x1]}\n", TRK_E_CONFIG,
     ":5: key 'entities[1].tags[0]': tag 0x1 is already worn by 'a'"},
    {BASE "tracker: 1\n", TRK_E_CONFIG,
     ":5: key 'tracker': expected a map, got a scalar"},
    {BASE "tracker: {lag: 1000}\n", TRK_E_CONFIG,
     ":5: key 'tracker.lag': expected an integer in [0, 64], got '1000'"},
    {BASE "tracker: {strongest: 1000}\n", TRK_E_CONFIG,
     ":5: key 'tracker.strongest': expected an integer in [0, 64], got '1000'"},
    {BASE "tracker: {nearest: 1000}\n", TRK_E_CONFIG,
     ":5: key 'tracker.nearest': expected an integer in [0, 64], got '1000'"},
    {BASE "tracker: {start_levels: 1000}\n", TRK_E_CONFIG,
     ":5: key 'tracker.start_levels': expected an integer in [0, 16], got '1000'"},
    {BASE "tracker: {start_spacing: 0}\n", TRK_E_CONFIG,
     ":5: key 'tracker.start_spacing': expected a value in [0.01, 100], got 0"},
    {BASE "tracker: {restart_gap: -1}\n", TRK_E_CONFIG,
     ":5: key 'tracker.restart_gap': expected a value in [0, 86400], got -1"},
    {BASE "tracker: {gate_mse: -1}\n", TRK_E_CONFIG,
     ":5: key 'tracker.gate_mse': expected a value in [0, 1e+06], got -1"},
    {BASE "tracker: {missing_rss: 1}\n", TRK_E_CONFIG,
     ":5: key 'tracker.missing_rss': expected a value in [-200, 0], got 1"},
    {BASE "tracker: {rss_sigma: 0}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_sigma': expected a value in [0.1, 100], got 0"},
    {BASE "tracker: {rss_clip: 101}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_clip': expected a value in [0, 100], got 101"},
    {BASE "tracker: {rss_min: -201}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_min': expected a value in [-200, 100], got -201"},
    {BASE "tracker: {rss_max: 101}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_max': expected a value in [-200, 100], got 101"},
    {BASE "tracker: {motion_sigma: -1}\n", TRK_E_CONFIG,
     ":5: key 'tracker.motion_sigma': expected a value in [0, 100], got -1"},
    {BASE "tracker: {rss_floor: 1}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_floor': expected a value in [-1000, 0], got 1"},
    {BASE "tracker: {rss_span: 201}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_span': expected a value in [0, 200], got 201"},
    {BASE "tracker: {motion_persistence: 1.5}\n", TRK_E_CONFIG,
     ":5: key 'tracker.motion_persistence': expected a value in [0, 1], got 1.5"},
    {BASE "tracker: {rss_min: -50, rss_max: -60}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_min': expected rss_min < rss_max, got -50 >= -60"},
    {BASE "tracker: {rss_norm: cube}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_norm': expected mean, sqrt or sum"},
    {BASE "tracker: {rss_sigma_auto: maybe}\n", TRK_E_CONFIG,
     ":5: key 'tracker.rss_sigma_auto': expected true or false, got 'maybe'"},
    {BASE "tracker: {soft_rt: 2}\n", TRK_E_CONFIG,
     ":5: key 'tracker.soft_rt': expected true or false, got '2'"},
    {BASE "tracker: {soft_smoothed: x}\n", TRK_E_CONFIG,
     ":5: key 'tracker.soft_smoothed': expected true or false, got 'x'"},
    {BASE "tracker: {body_model: magic}\n", TRK_E_CONFIG,
     ":5: key 'tracker.body_model': expected none, ou or table"},
    {BASE "tracker: {body_comp: 61}\n", TRK_E_CONFIG,
     ":5: key 'tracker.body_comp': expected a value in [0, 60] dB, got 61"},
    {BASE "tracker: {rss_norm: sqrt, rss_sigma_auto: true, soft_rt: true, soft_smoothed: true,"
          " body_model: ou, body_comp: 6}\n",
     TRK_OK, ""},
    {BASE "output: 1\n", TRK_E_CONFIG,
     ":5: key 'output': expected a map, got a scalar"},
    {BASE "output: {stdout: 3}\n", TRK_E_CONFIG,
     ":5: key 'output.stdout': expected true or false, got '3'"},
    {BASE "output: {kinds: rt}\n", TRK_E_CONFIG,
     ":5: key 'output.kinds': expected a list, got a scalar"},
    {BASE "output: {kinds: [rt, fast]}\n", TRK_E_CONFIG,
     ":5: key 'output.kinds[1]': expected rt or smoothed"},
    {BASE "output: {kinds: [rt, smoothed]}\n", TRK_OK, ""},
    {BASE "output: {socket: {port: 1}}\n", TRK_E_CONFIG,
     ":5: key 'output.socket': unknown key 'port'"},
    {BASE "output: {socket: {tcp_port: 7000, tcp_addr: 'nowhere'}}\n", TRK_E_CONFIG,
     ":5: key 'output.socket.tcp_addr': expected an IPv4 address like 127.0.0.1, got 'nowhere'"},
    {BASE "output: {socket: {path: /run/t.sock, client_buf: 100}}\n", TRK_E_CONFIG,
     ":5: key 'output.socket.client_buf': expected an integer in [4096, 16777216], got '100'"},
    {BASE "output: {mqtt: {port: 1883}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.host': required key missing"},
    {BASE "output: {mqtt: {host: h, color: 1}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt': unknown key 'color'"},
    {BASE "output: {mqtt: {host: h, certfile: c.pem}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.certfile': a TLS client certificate needs both certfile and keyfile"},
    {BASE "output: {mqtt: {host: h, keyfile: k.pem}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.keyfile': a TLS client certificate needs both certfile and keyfile"},
    {BASE "output: {mqtt: {host: h, certfile: c.pem, keyfile: k.pem}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.certfile': a client certificate needs TLS: give cafile or capath"},
    {BASE "output: {mqtt: {host: h, keepalive: 2}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.keepalive': expected an integer in [5, 65535], got '2'"},
    {BASE "output: {mqtt: {host: h, queue_max: 0}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.queue_max': expected an integer in [1, 1000000], got '0'"},
    {BASE "output: {mqtt: {host: h, backoff_min: 10, backoff_max: 5}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.backoff_max': backoff_max (5 s) is shorter than backoff_min (10 s)"},
    {BASE "output: {mqtt: {host: h, backoff_min: 0.01}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.backoff_min': expected a value in [0.1, 3600], got 0.01"},
    {BASE "output: {mqtt: {host: h, discovery: x}}\n", TRK_E_CONFIG,
     ":5: key 'output.mqtt.discovery': expected true or false, got 'x'"},
    {BASE "learning: 1\n", TRK_E_CONFIG,
     ":5: key 'learning': expected a map, got a scalar"},
    {BASE "learning: {enable: true, output: l.site, mode: fork}\n", TRK_E_CONFIG,
     ":5: key 'learning.mode': expected thread or blocking"},
    {BASE "learning: {enable: true, output: l.site, min_gain: 1}\n", TRK_E_CONFIG,
     ":5: key 'learning.min_gain': expected a value in [0, 0.99], got 1"},
    {BASE "learning: {enable: true, output: l.site, max_offset: 61}\n", TRK_E_CONFIG,
     ":5: key 'learning.max_offset': expected a value in [0, 60], got 61"},
    {BASE "learning: {enable: true, output: l.site, max_mean_offset: -1}\n", TRK_E_CONFIG,
     ":5: key 'learning.max_mean_offset': expected a value in [0, 60], got -1"},
    {BASE "learning: {enable: true, output: l.site, max_measurements: 5}\n", TRK_E_CONFIG,
     ":5: key 'learning.max_measurements': expected an integer in [10, 10000000], got '5'"},
    {BASE "learning: {enable: true, output: l.site, min_measurements: 0}\n", TRK_E_CONFIG,
     ":5: key 'learning.min_measurements': expected an integer in [1, 10000000], got '0'"},
    {BASE "learning: {enable: true, output: l.site, iterations: 0}\n", TRK_E_CONFIG,
     ":5: key 'learning.iterations': expected an integer in [1, 100], got '0'"},
    {BASE "learning: {enable: true, output: l.site, calibration: cubic}\n", TRK_E_CONFIG,
     ":5: key 'learning.calibration': expected none, shift or linear"},
    {BASE "learning: {enable: 3}\n", TRK_E_CONFIG,
     ":5: key 'learning.enable': expected true or false, got '3'"},
    {BASE "log: 1\n", TRK_E_CONFIG,
     ":5: key 'log': expected a map, got a scalar"},
    {BASE "log: {level: loud}\n", TRK_E_CONFIG,
     ":5: key 'log.level': expected error, warning, info or debug, got 'loud'"},
    {BASE "log: {file: x}\n", TRK_E_CONFIG,
     ":5: key 'log': unknown key 'file'"},
    {BASE "aggregator: 1\n", TRK_E_CONFIG,
     ":5: key 'aggregator': expected a map, got a scalar"},
    {BASE "aggregator: {window: 0}\n", TRK_E_CONFIG,
     ":5: key 'aggregator.window': expected a value in [0.05, 60], got 0"},
    {BASE "aggregator: {grace: 61}\n", TRK_E_CONFIG,
     ":5: key 'aggregator.grace': expected a value in [0, 60], got 61"},
    {BASE "aggregator: {combine: median}\n", TRK_E_CONFIG,
     ":5: key 'aggregator.combine': expected mean or max_per_packet"},
    {BASE "aggregator: {size: 1}\n", TRK_E_CONFIG,
     ":5: key 'aggregator': unknown key 'size'"},
    {BASE "unknown_tags: {max: -1}\n", TRK_E_CONFIG,
     ":5: key 'unknown_tags.max': expected an integer in [0, 100000], got '-1'"},
};

static void test_each_case(void **state)
{
    char want[768], err[512];
    size_t i;
    int bad = 0;
    (void)state;
    for (i = 0; i < sizeof(k_cases) / sizeof(k_cases[0]); i++) {
        trkd_config_t c;
        trk_status_t st;
        err[0] = '\0';
        st = trkd_config_parse(&c, "t.yaml", k_cases[i].doc, strlen(k_cases[i].doc), err,
                               sizeof err);
        if (st == TRK_OK) {
            st = trkd_config_check(&c, err, sizeof err);
        }
        snprintf(want, sizeof want, "%s%s", st == TRK_OK ? "" : "t.yaml", k_cases[i].msg);
        if (st != k_cases[i].st || strcmp(err, want) != 0) {
            print_message("case %zu: status %d, message '%s'\n", i, (int)st,
                          strncmp(err, "t.yaml", 6) == 0 ? err + 6 : err);
            bad++;
        }
        trkd_config_free(&c);
    }
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
