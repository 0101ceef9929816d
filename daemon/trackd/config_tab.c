/* trackd's config schema (docs/config.md): one row per key with its type, field, range,
 * default and meaning. cfgtab.c applies the rows, trkd-cfgdoc prints them as the doc's
 * tables; the rules between keys are in config_rules.c, sources and entities in config.c.
 *
 * A new section: its rows and its trkd_cfg_table_t (here, or in its own file with the table
 * declared in config_int.h), a TRKD_CFG_SECTION row in the parent's rows, its cross-key rules
 * as the table's check; give the table a name and add a <!-- cfgdoc:NAME --> block to
 * docs/config.md for its own doc table (a NULL name prints its rows inline, "parent.key"). */
#include <stddef.h>

#include "agg.h"
#include "config_int.h"
#include "registry.h"
#include "relearn.h"
#include "trk/body.h"
#include "trk/learn.h"
#include "trk/tracker.h"
#include "web.h"

/* Word lists in the order of the values they stand for (an ENUM stores the index). */
static const char *const k_levels[] = {"error", "warning", "info", "debug", NULL}; /* trkd_log_level_t */
static const char *const k_combines[] = {"mean", "max_per_packet", NULL};          /* trkd_combine_t */
static const char *const k_norms[] = {"mean", "sqrt", "sum", NULL};                /* TRK_RSS_NORM_* */
static const char *const k_models[] = {"none", "ou", "table", NULL};               /* trk_body_model_t */
static const char *const k_kinds[] = {"rt", "smoothed", NULL};
static const char *const k_modes[] = {"thread", "blocking", NULL};       /* learn.blocking */
static const char *const k_calibs[] = {"none", "shift", "linear", NULL}; /* trkd_calib_method_t */
static const char *const k_cmodes[] = {"none", "joint", NULL};           /* calib.joint */

/* clang-format off */
static const trkd_cfg_row_t k_log_rows[] = {
    {.key = "level", .type = TRKD_CFG_CUSTOM, TRKD_CFG_AT(trkd_config_t, log_level),
     .fn = trkd_config_log_level, .words = k_levels,
     .help = "most verbose level written. `-l` overrides it."},
};
/* clang-format on */
static const trkd_cfg_table_t k_log = TRKD_CFG_TABLE(NULL, k_log_rows, -1, NULL);

/* clang-format off */
static const trkd_cfg_row_t k_aggregator_rows[] = {
    {.key = "window", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, window_s),
     .min = 0.05, .max = 60, .def = 1.0, .unit = "s",
     .help = "length of a measurement window = the tracker's update interval"},
    {.key = "grace", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, grace_s),
     .min = 0, .max = 60, .def = 0.3, .unit = "s",
     .help = "how long a window stays open after its end for frames that arrive late"},
    {.key = "duplicate_horizon", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, dedup_s),
     .min = 0, .max = 20, .def = 2.0, .unit = "s",
     .help = "the same (tag, sequence number) heard by the same AP within this time is one packet"},
    {.key = "combine", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(trkd_config_t, combine),
     .def = TRKD_COMBINE_MEAN, .words = k_combines,
     .help = "how one AP's several receivers (e.g. two radio modules per anchor) that report the same "
             "packet count: `mean` averages every reading; `max_per_packet` keeps each packet's "
             "strongest copy, then averages the packets"},
    {.key = "packet_gap", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, packet_gap_s),
     .min = 0, .max = 0.1, .def = 0.005, .unit = "s",
     .help = "`max_per_packet`: readings of one tag at one AP without sequence numbers at most this far "
             "from the packet's first reading are copies of one packet"},
    {.key = "aps_per_tag", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, aps_per_tag),
     .min = 1, .max = TRKD_AGG_MAX_APS, .def = TRKD_POOL_APS_PER_TAG,
     .help = "sizes the window pool shared by all entities: room for every tag slot (configured tags + "
             "`unknown_tags.max`) to be heard by this many APs in each window open at once (1 + grace / "
             "window rounded up), at least 16 384 sums. An average: a tag heard by more borrows from "
             "those heard by fewer. A reading that finds the pool full is dropped and counted "
             "(`pool_full`, warned about once a minute). 16 bytes per sum (32 with `max_per_packet`)"},
};
/* clang-format on */
static const trkd_cfg_table_t k_aggregator =
    TRKD_CFG_TABLE("aggregator", k_aggregator_rows, -1, trkd_config_check_aggregator);

/* clang-format off */
static const trkd_cfg_row_t k_unknown_rows[] = {
    {.key = "track", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, track_unknown),
     .def = 0,
     .help = "track tags that no entity wears, each as its own entity `tag-0x1234`"},
    {.key = "max", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, max_unknown),
     .min = 0, .max = 100000, .def = 16,
     .help = "at most this many unknown-tag entities at once; frames of further new tags are counted "
             "and dropped. Costs about 300 bytes per slot at start, and about 0.6 KiB (window state) "
             "plus one tracker (about 5 KiB) per unknown tag actually being tracked, and its share of "
             "the window pool (see \"Memory\")"},
};
/* clang-format on */
static const trkd_cfg_table_t k_unknown = TRKD_CFG_TABLE(NULL, k_unknown_rows, -1, NULL);

/* clang-format off */
static const trkd_cfg_row_t k_tracker_rows[] = {
    {.key = "max_paths", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, tracker.max_paths),
     .min = 1, .max = TRK_TRACKER_MAX_PATHS, .flags = TRKD_CFG_NODEF,
     .help = "MP, paths kept per update"},
    {.key = "lag", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, tracker.lag),
     .min = 0, .max = TRK_TRACKER_MAX_LAG, .flags = TRKD_CFG_NODEF,
     .help = "L, smoothing delay in updates"},
    {.key = "strongest", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, tracker.n_strongest),
     .min = 0, .max = TRK_MAX_MEAS_APS, .flags = TRKD_CFG_NODEF,
     .help = "per tag, the N strongest readings (the seed's rule)"},
    {.key = "nearest", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, tracker.n_nearest),
     .min = 0, .max = TRK_MAX_MEAS_APS, .flags = TRKD_CFG_NODEF,
     .help = "per tag, also the readings of the N APs the radio map puts strongest at the track's "
             "position (docs/tracker.md, \"Which readings\"); `strongest` and `nearest` both 0 = every "
             "heard AP"},
    {.key = "start_levels", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, tracker.start_levels),
     .min = 0, .max = TRK_TRACKER_MAX_START_LEVELS, .flags = TRKD_CFG_NODEF,
     .help = "robust start circles"},
    {.key = "start_spacing", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.start_spacing_m),
     .min = 0.01, .max = 100, .flags = TRKD_CFG_NODEF, .unit = "m",
     .help = "distance between the circles"},
    {.key = "restart_gap", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.restart_gap_s),
     .min = 0, .max = 86400, .flags = TRKD_CFG_NODEF, .unit = "s",
     .help = "silence that restarts a track with the robust start (0 = never)"},
    {.key = "gate_mse", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.gate_mse_db2),
     .min = 0, .max = 1e6, .flags = TRKD_CFG_NODEF, .unit = "dB²",
     .help = "candidates with a larger mean (clipped) squared difference are dropped; 0 = off"},
    {.key = "missing_rss", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.missing_rss_dbm),
     .min = -200, .max = 0, .flags = TRKD_CFG_NODEF, .unit = "dBm",
     .help = "reference where the radio map expects nothing"},
    {.key = "rss_sigma", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.rss_sigma_db),
     .min = 0.1, .max = 100, .flags = TRKD_CFG_NODEF, .unit = "dB",
     .help = "RSS noise of one reading in the cost; with `rss_sigma_auto` the start value and upper "
             "bound (docs/tracker.md, \"The cost\")"},
    {.key = "rss_sigma_auto", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, tracker.rss_sigma_auto),
     .flags = TRKD_CFG_NODEF,
     .help = "the sigma follows the readings: 1.5 x the RMS difference at the best path's end, 2 dB .. "
             "`rss_sigma`"},
    {.key = "rss_norm", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(trkd_config_t, tracker.rss_norm),
     .words = k_norms, .flags = TRKD_CFG_NODEF,
     .help = "how the RSS term grows with the number of readings: sum (independent readings), mean x "
             "sqrt(n), mean"},
    {.key = "rss_clip", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.rss_clip_sigma),
     .min = 0, .max = 100, .flags = TRKD_CFG_NODEF, .unit = "sigmas",
     .help = "a reading's difference beyond this many sigmas costs no more (one wild reading cannot "
             "drag the path); 0 = no clipping"},
    {.key = "rss_min", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.rss_min_dbm),
     .min = -200, .max = 100, .flags = TRKD_CFG_NODEF, .unit = "dBm",
     .help = "readings below are implausible: dropped and counted"},
    {.key = "rss_max", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.rss_max_dbm),
     .min = -200, .max = 100, .flags = TRKD_CFG_NODEF, .unit = "dBm",
     .help = "readings above are implausible: dropped and counted (`rss_min` < `rss_max`)"},
    {.key = "rss_span", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.rss_span_db),
     .min = 0, .max = 200, .flags = TRKD_CFG_NODEF, .unit = "dB",
     .help = "use only readings within this of the tag's strongest; 0 = all. 20 suits body-worn tags "
             "under ceiling nodes (the demo)"},
    {.key = "rss_floor", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.rss_floor_dbm),
     .min = -1000, .max = 0, .flags = TRKD_CFG_NODEF, .unit = "dBm",
     .help = "the receivers' sensitivity: a reference below it is compared as this value; -1000 = off"},
    {.key = "motion_sigma", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.motion_sigma_m),
     .min = 0, .max = 100, .flags = TRKD_CFG_NODEF, .unit = "m",
     .help = "deviation from the constant-velocity prediction per reach step; 0 = no motion term"},
    {.key = "motion_persistence", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, tracker.motion_persistence),
     .min = 0, .max = 1, .flags = TRKD_CFG_NODEF,
     .help = "share of the last move the prediction carries on (1 constant velocity, 0 none)"},
    {.key = "soft_rt", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, tracker.soft_rt),
     .flags = TRKD_CFG_NODEF,
     .help = "the real-time position is the cost-weighted mean of the kept paths' ends, placed on the "
             "walkable grid; false = the best path's end"},
    {.key = "soft_smoothed", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, tracker.soft_smoothed),
     .flags = TRKD_CFG_NODEF,
     .help = "the same for the smoothed position"},
    {.key = "body_model", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(trkd_config_t, body_model),
     .def = TRK_BODY_MODEL_NONE, .words = k_models,
     .help = "body-shadow compensation of tags with a `body`: none (offsets only), over/under (eq. "
             "3.8), or each mount's parametric default direction table (eq. 3.9). An entity with no "
             "active term is tracked exactly as without compensation."},
    {.key = "body_comp", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, body_comp_db),
     .min = 0, .max = 60, .def = TRK_BODY_DEFAULT_COMP_DB, .unit = "dB",
     .help = "the eq. 3.8 compensation range (model `ou`)"},
};
/* clang-format on */
static const trkd_cfg_table_t k_tracker =
    TRKD_CFG_TABLE("tracker", k_tracker_rows, -1, trkd_config_check_tracker);

/* clang-format off */
static const trkd_cfg_row_t k_socket_rows[] = {
    {.key = "path", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, sock_path),
     .help = "unix socket streaming the same JSON, VERSION banner first"},
    {.key = "tcp_port", .type = TRKD_CFG_INT, TRKD_CFG_AT(trkd_config_t, sock_tcp_port),
     .min = 0, .max = 65535, .def = 0,
     .doc_def = "0 (off)",
     .help = "TCP port for the same stream"},
    {.key = "tcp_addr", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, sock_tcp_addr),
     .doc_def = "`127.0.0.1`",
     .help = "IPv4 address the TCP listener binds; anything beyond loopback must be asked for here. "
             "Needs `tcp_port`."},
    {.key = "max_clients", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, sock_max_clients),
     .min = 1, .max = TRKD_SOCK_MAX_CLIENTS, .def = 0,
     .doc_def = "16",
     .help = "clients at once; further connections are accepted and closed at once"},
    {.key = "client_buf", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, sock_client_buf),
     .min = 4096, .max = 16777216, .def = 0, .unit = "bytes",
     .doc_def = "65536 bytes",
     .help = "bytes buffered per client; a client that falls further behind is "
             "disconnected"},
};
/* clang-format on */
static const trkd_cfg_table_t k_socket = TRKD_CFG_TABLE(NULL, k_socket_rows, -1, trkd_config_check_socket);

/* output.mqtt.raw_reports: its own keys, parsed in config_mqttsrc.c with the MQTT source's. */
static trk_status_t prv_raw_reports(trkd_ctx_t *cx, const trkd_node_t *n, void *base,
                                    const trkd_cfg_row_t *row)
{
    (void)row;
    return trkd_config_raw_reports(cx, base, n);
}

/* clang-format off */
static const trkd_cfg_row_t k_mqtt_rows[] = {
    {.key = "host", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_host),
     .flags = TRKD_CFG_REQUIRED,
     .doc_def = "none (off)",
     .help = "broker; required when `mqtt` is given"},
    {.key = "port", .type = TRKD_CFG_INT, TRKD_CFG_AT(trkd_config_t, mqtt_port),
     .min = 1, .max = 65535, .def = 1883,
     .help = "broker port"},

    {.key = "prefix", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_prefix),
     .def_str = "trackd",
     .help = "base topic"},
    {.key = "username", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_user),
     .help = "user name at the broker"},

    {.key = "password", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_password),
     .help = "the user's password; a password needs a username"},

    {.key = "cafile", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_cafile),
     .help = "CA file; enables TLS"},
    {.key = "capath", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_capath),
     .help = "directory of CA certificates (`c_rehash` layout); enables TLS"},
    {.key = "certfile", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_certfile),
     .help = "TLS client certificate (PEM); with `keyfile`, and only with `cafile` or `capath`"},

    {.key = "keyfile", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_keyfile),
     .help = "the client certificate's key (PEM); with `certfile`"},

    {.key = "discovery", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, mqtt_discovery),
     .def = 1,
     .help = "Home Assistant discovery (device_tracker per entity)"},
    {.key = "node_id", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_node_id),
     .doc_def = "`trackd`",
     .help = "gateway id in discovery topics and unique ids, A-Z a-z 0-9 `_` `-`; give each gateway on "
             "one broker its own"},
    {.key = "client_id", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_config_t, mqtt_client_id),
     .doc_def = "`trackd-<node_id>`",
     .help = "MQTT client id (the broker disconnects an older client with the same id)"},
    {.key = "qos", .type = TRKD_CFG_INT, TRKD_CFG_AT(trkd_config_t, mqtt_qos),
     .min = 0, .max = 1, .def = 0,
     .help = "0 or 1: QoS of state, attributes and tag messages (availability and discovery always use "
             "1)"},
    {.key = "keepalive", .type = TRKD_CFG_INT, TRKD_CFG_AT(trkd_config_t, mqtt_keepalive_s),
     .min = 5, .max = 65535, .def = 15, .unit = "s", .flags = TRKD_CFG_DEF_GIVEN,
     .help = "a broker that hangs is noticed within 1.5 x this"},
    {.key = "persistent", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, mqtt_persistent),
     .def = 0,
     .help = "`true`: a persistent session (clean_session false, the stable `client_id`): QoS 1 "
             "messages not yet acknowledged when the connection died are kept by the broker and resent "
             "by trackd after the reconnect. Use with `qos: 1`"},
    {.key = "queue_max", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, mqtt_queue_max),
     .min = 1, .max = 1000000, .def = 256, .flags = TRKD_CFG_DEF_GIVEN,
     .help = "messages held while the broker is away; a newer message of a queued topic "
             "replaces it, otherwise the oldest are dropped first (counted, logged). About 1.3 KiB per "
             "message, touched only as the queue fills"},
    {.key = "backoff_min", .type = TRKD_CFG_MS, TRKD_CFG_AT(trkd_config_t, mqtt_backoff_min_ms),
     .min = 0.1, .max = 3600, .def = 1, .unit = "s", .flags = TRKD_CFG_DEF_GIVEN,
     .help = "first reconnect delay, doubling up to `backoff_max`, each wait drawn from [delay/2, delay]"},

    {.key = "backoff_max", .type = TRKD_CFG_MS, TRKD_CFG_AT(trkd_config_t, mqtt_backoff_max_ms),
     .min = 0.1, .max = 3600, .def = 15, .unit = "s", .flags = TRKD_CFG_DEF_GIVEN,
     .help = "longest reconnect delay; must not be shorter than `backoff_min`"},
    {.key = "raw_reports", .type = TRKD_CFG_CUSTOM, .fn = prv_raw_reports,
     .doc_type = "map", .doc_def = "off",
     .help = "publish every decoded frame for trackers elsewhere (`enable`, `gateway`, `batch`, "
             "`shards`, `qos`; docs/trackd.md \"Several gateways\", docs/mqtt.md \"Raw reports\")"},

};
/* clang-format on */
static const trkd_cfg_table_t k_mqtt = TRKD_CFG_TABLE(NULL, k_mqtt_rows, -1, trkd_config_check_mqtt);

/* clang-format off */
static const trkd_cfg_row_t k_output_rows[] = {
    {.key = "stdout", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, out_stdout),
     .def = 1,
     .help = "JSON lines on standard output (docs/output-format.md)"},
    {.key = "measurements", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_config_t, out_measurements),
     .def = 0,
     .help = "also MEASUREMENT objects on stdout (`--measurements`)"},
    {.key = "stdout_buffer", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, out_stdout_buf),
     .min = 65536, .max = 1073741824, .def = 1048576, .unit = "bytes",
     .help = "lines waiting for a slow stdout reader; when full, new lines "
             "are dropped and counted (docs/output-format.md \"Transports\")"},
    {.key = "exit_wait", .type = TRKD_CFG_MS, TRKD_CFG_AT(trkd_config_t, out_exit_wait_ms),
     .min = 0, .max = 30, .def = 1, .unit = "s",
     .help = "at SIGTERM (and at the end of the input) each output still holding data "
             "for a slow reader (stdout, socket clients, a FIFO as recording or export) waits at most "
             "this long; what is left is logged as lost"},
    {.key = "kinds", .type = TRKD_CFG_CUSTOM, TRKD_CFG_AT(trkd_config_t, out_rt),
     .words = k_kinds, .fn = trkd_config_kinds,
     .doc_type = "list of `rt`, `smoothed`", .doc_def = "`[rt, smoothed]`",
     .help = "which positions are published"},
    {.key = "pcap", .type = TRKD_CFG_PATH, TRKD_CFG_AT(trkd_config_t, pcap),
     .help = "export every decoded frame (all sources, also tags no entity wears) as pcapng, link type "
             "283 (IEEE 802.15.4 TAP), for Wireshark/tshark; layout in docs/output-format.md. The "
             "packet time is the gateway clock (the capture's time during a fast replay). The file is "
             "created (truncated) at start and again on SIGHUP. `--pcap` overrides it."},
    {.key = "socket", .type = TRKD_CFG_SECTION,
     .sub = &k_socket},
    {.key = "mqtt", .type = TRKD_CFG_SECTION,
     .sub = &k_mqtt},
};
/* clang-format on */
static const trkd_cfg_table_t k_output = TRKD_CFG_TABLE("output", k_output_rows, -1, NULL);

/* clang-format off */
static const trkd_cfg_row_t k_learning_rows[] = {
    {.key = "enable", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_learn_cfg_t, enable),
     .def = 0,
     .help = "collect, calibrate and re-learn. Needs `site`, and `output` or `calibration.state_dir`."},
    {.key = "output", .type = TRKD_CFG_PATH, TRKD_CFG_AT(trkd_learn_cfg_t, output),
     .doc_def = "`<calibration.state_dir>/learned.site`",
     .help = "the learned site file, written crash-safely on every switch (the one before is kept as "
             "`<output>.prev`). Relative to the config file; must not be the `site` file itself. "
             "Without `calibration.state_dir` it must be given."},
    {.key = "resume", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_learn_cfg_t, resume),
     .def = 1,
     .help = "at start (and after a SIGHUP reload) begin from `output` when it holds a map learned "
             "from this `site` (checked cell by cell: the learned map must be the site's map plus one "
             "offset per (zone, AP)); a learned file of another base (the site was edited) is logged "
             "and ignored, a damaged one is logged and refused by `--check-config`. `false`: always "
             "start from the site's map."},
    {.key = "every", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_learn_cfg_t, every_s),
     .min = 1, .max = 7.0 * 86400.0, .def = 3600, .unit = "s",
     .help = "re-learn period on the gateway clock (the capture's clock during a fast replay); the "
             "first one is `every` after the first data"},
    {.key = "mode", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(trkd_learn_cfg_t, blocking),
     .def = 0, .words = k_modes,
     .help = "`thread`: learn on a worker thread while the loop keeps reading (the result is applied on "
             "the loop's thread); `blocking`: learn in the loop (reads pause; deterministic; for "
             "replays and emulators without threads)"},
    {.key = "min_measurements", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_learn_cfg_t, min_meas),
     .min = 1, .max = 10000000, .def = TRKD_RELEARN_DEF_MIN_TRAIN,
     .help = "no re-learn before this many training measurements; below `max_measurements`"},
    {.key = "max_measurements", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_learn_cfg_t, max_meas),
     .min = 10, .max = 10000000, .def = TRKD_RELEARN_DEF_MAX_MEAS,
     .help = "measurements kept (one per entity and window; the oldest are dropped), i.e. 10 h of one "
             "entity at 1 s windows"},
    {.key = "chunk", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_learn_cfg_t, chunk_s),
     .min = 1, .max = 86400, .def = TRKD_RELEARN_DEF_CHUNK_S, .unit = "s",
     .help = "each entity's stream is cut into chunks this long for the split"},
    {.key = "holdback_every", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_learn_cfg_t, holdback_every),
     .min = 2, .max = 1000, .def = TRKD_RELEARN_DEF_HOLDBACK,
     .help = "every n-th chunk is held back for validation, the others are learned from"},
    {.key = "min_gain", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_learn_cfg_t, min_gain),
     .min = 0, .max = 0.99, .def = TRKD_RELEARN_DEF_MIN_GAIN,
     .help = "relative drop of the held-back score a learned map needs to be switched in (0.02 = 2 %); "
             "a map that validates worse is never switched in"},
    /* max_offset: docs/learning.md "A stricter guard": 18 simulated runs, failures >= 26.8 dB, good <= 21.5. */
    {.key = "max_offset", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_learn_cfg_t, max_offset_db),
     .min = 0, .max = 60, .def = 24, .unit = "dB",
     .help = "offset guard (0 = off): a learned map with any (room, AP) offset larger than this in magnitude is "
             "not switched in, however well it validates. Self-consistent wrong reconstructions drive "
             "offsets toward the 30 dB clamp (docs/learning.md, \"A stricter guard\")."},
    {.key = "max_mean_offset", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_learn_cfg_t, max_mean_offset_db),
     .min = 0, .max = 60, .def = 0, .unit = "dB",
     .doc_def = "0 (off)",
     .help = "offset guard on the mean magnitude of the learned offsets (weaker separator in the "
             "measurements; off by default)"},
    {.key = "calibration", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(trkd_learn_cfg_t, calib),
     .def = TRKD_CALIB_SHIFT, .words = k_calibs,
     .help = "per-tag self-calibration applied before every tracker update: offset (eq. 4.6) or slope "
             "and offset; `none` feeds readings as they come"},
    {.key = "iterations", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_learn_cfg_t, iterations),
     .min = 1, .max = TRK_LEARN_MAX_ITER, .def = 10,
     .help = "learning iterations at most (stops earlier when the offsets change by less than 0.05 dB)"},
    {.key = "zone", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_learn_cfg_t, zone_m),
     .min = 0, .max = 1000, .def = TRK_LEARN_DEFAULT_ZONE_M, .unit = "m",
     .help = "cells outside any room (an open office, an occupancy-map site) are learned in automatic "
             "zones: squares of this side on each floor's grid (docs/learning.md, \"Automatic zones\"); 0 "
             "= such cells are never learned"},
};
/* clang-format on */
static const trkd_cfg_table_t k_learning = TRKD_CFG_TABLE(
    "learning", k_learning_rows, (long)offsetof(trkd_learn_cfg_t, line), trkd_config_check_learning);

/* clang-format off */
static const trkd_cfg_row_t k_calibration_rows[] = {
    {.key = "mode", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(trkd_calib_cfg_t, joint),
     .def = 1, .words = k_cmodes,
     .help = "`joint`: estimate and correct every tag without a configured `offset` (measured: the demo "
             "capture 2.41 / 1.90 -> 1.07 / 1.12 m RT / smoothed, 0.93 / 0.90 m with the demo's "
             "rss_span (0.93 / 0.93 before the body tables' fine grids, docs/body.md); the real "
             "flat_ble runs with the plan-only map robot 2.30 / 2.65 -> 1.47 / 1.72 m, walk 3.34 / 3.89 "
             "-> 1.39 / 1.58 m, at 1 m cells); `none`: no correction, but the first `warn_windows` "
             "windows of each tag are still estimated for the warning below"},
    {.key = "state_dir", .type = TRKD_CFG_PATH, TRKD_CFG_AT(trkd_calib_cfg_t, state_dir),
     .max = TRKD_PATH_MAX - 2,
     .help = "directory of `tagcal.state` (each tag's offset, written atomically every `save_every` "
             "while it changes and at exit, the previous version kept as `tagcal.state.prev`); restored "
             "at start. Relative to the config file. `--check-config` refuses a corrupt state file "
             "(naming file:line); a real start logs the same error and starts uncalibrated"},
    {.key = "warn_offset", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_calib_cfg_t, warn_db),
     .min = 1, .max = 60, .def = 10, .unit = "dB",
     .help = "a tag whose readings are more than this off the radio map after `warn_windows` windows is "
             "logged as a warning naming the likely cause (the map's reference level vs the radio: "
             "`radio.preset` / `ref_dbm` in the site, the tag's `offset`)"},
    {.key = "warn_windows", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_calib_cfg_t, warn_windows),
     .min = 1, .max = 100000, .def = 10, .unit = "windows",
     .help = "windows before the warning is decided"},
    {.key = "save_every", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_calib_cfg_t, save_every_s),
     .min = 1, .max = 86400, .def = 60, .unit = "s",
     .help = "state written at most this often"},
    {.key = "sensitivity", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_calib_cfg_t, sensitivity_dbm),
     .min = -150, .max = 0, .def = -1000, .flags = TRKD_CFG_DEF_OK, .unit = "dBm",
     .doc_def = "unknown",
     .help = "the receivers' sensitivity in raw readings: readings near it are biased high (weaker "
             "packets are lost); the estimate then compares with the map floored there"},
    {.key = "refine_every", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_calib_cfg_t, refine_every),
     .min = 1, .max = 100000, .def = 60, .unit = "windows",
     .help = "`joint`: a tag's first 30 windows all refine its estimate, then every this many (a pass "
             "over the radio map each; 1 = every window)"},
    {.key = "strongest", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_calib_cfg_t, strongest),
     .min = 0, .max = TRK_MAX_MEAS_APS, .def = 10,
     .help = "readings per window the estimate uses, strongest first (0 = all; 10 measured better on "
             "the demo, 1.08 / 1.06 -> 0.93 / 0.93 m before the body tables' fine grids, 1.08 / 1.06 -> "
             "0.93 / 0.90 m with them, and costs a sixth of all 57)"},
    {.key = "node_reports", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_calib_cfg_t, node_reports),
     .def = 0,
     .help = "frames whose transmitter (tag address) is an AP id of the site are node-to-node "
             "readings, not tags: every `node_fit_every` seconds each AP's level and slope are fitted "
             "from them and the trackers switch to the corrected map (docs/learning.md, \"Node-to-node "
             "calibration\"). With `learning.enable` the corrected map becomes the learner's base, and "
             "the learned offsets apply on top of it."},
    {.key = "node_fit_every", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_calib_cfg_t, node_fit_every_s),
     .min = 1, .max = 86400, .def = 60, .unit = "s",
     .help = "node-to-node fit period on the gateway clock"},
    {.key = "node_slope", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_calib_cfg_t, node_slope),
     .def = 1,
     .help = "also fit each AP's slope (needs 5 nodes heard over distances a factor 2 apart); "
             "`false`: levels only"},
};
/* clang-format on */
static const trkd_cfg_table_t k_calibration =
    TRKD_CFG_TABLE("calibration", k_calibration_rows, (long)offsetof(trkd_calib_cfg_t, line), NULL);

/* clang-format off */
static const trkd_cfg_row_t k_web_rows[] = {
    {.key = "enable", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(trkd_web_conf_t, enable),
     .def = 0,
     .help = "serve the page, `/site.json`, `/events` and `/stats`"},
    {.key = "addr", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_web_conf_t, addr),
     .def_str = "127.0.0.1",
     .help = "IPv4 address to listen on; `0.0.0.0` for every interface (set a `token` then)"},
    {.key = "token", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_web_conf_t, token),
     .help = "access token, at most 128 of `A-Z a-z 0-9 - . _ ~`; when set, `/site.json`, `/events` and "
             "`/stats` need `?token=TOKEN` (open the page as `http://host:8080/?token=TOKEN`) or "
             "`Authorization: Bearer TOKEN`, and answer 401 otherwise"},
    {.key = "root", .type = TRKD_CFG_PATH, TRKD_CFG_AT(trkd_web_conf_t, root),
     .doc_def = "found at run time",
     .help = "directory with `index.html`, `app.js`, `style.css`; relative to this file. Unset: "
             "`../share/trackd/www` next to the trackd binary, else the source tree of the build, else "
             "the install prefix's `share/trackd/www`; `--check-config` fails when none has the page"},
    {.key = "port", .type = TRKD_CFG_INT, TRKD_CFG_AT(trkd_web_conf_t, port),
     .min = 0, .max = 65535, .def = TRKD_WEB_DEFAULT_PORT,
     .help = "TCP port; 0 takes any free port (logged: `web: live map on http://ADDR:PORT/`)"},
    {.key = "max_clients", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_web_conf_t, max_clients),
     .min = 1, .max = TRKD_WEB_MAX_CLIENTS, .def = TRKD_WEB_DEFAULT_CLIENTS,
     .help = "browsers streaming at once; one more gets HTTP 503"},
    {.key = "client_buf", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_web_conf_t, client_buf),
     .min = TRKD_WEB_MIN_BUF, .max = 16777216, .def = TRKD_WEB_DEFAULT_BUF, .unit = "bytes",
     .help = "bytes of events buffered per browser (and as its socket's kernel send "
             "buffer); an event that does not fit is dropped for that browser and counted (STATS "
             "`web.dropped`)"},
};
/* clang-format on */
static const trkd_cfg_table_t k_web =
    TRKD_CFG_TABLE("web", k_web_rows, (long)offsetof(trkd_web_conf_t, line), trkd_config_check_web);

/* clang-format off */
static const trkd_cfg_row_t k_root_rows[] = {
    {.key = "site", .type = TRKD_CFG_PATH, TRKD_CFG_AT(trkd_config_t, site),
     .help = "compiled site file (`track-site compile`), or a site JSON (`.json`/`.yaml`) compiled at "
             "start. Without one trackd aggregates but tracks nobody. `--site` overrides it."},
    {.key = "record", .type = TRKD_CFG_PATH, TRKD_CFG_AT(trkd_config_t, record),
     .help = "record every byte read into this capture file. `--record` overrides it."},
    {.key = "log", .type = TRKD_CFG_SECTION,
     .sub = &k_log},
    {.key = "sources", .type = TRKD_CFG_CUSTOM, TRKD_CFG_AT(trkd_config_t, sources),
     .fn = trkd_config_sources, .flags = TRKD_CFG_REQUIRED,
     .doc_type = "list, 1..32",
     .help = "the inputs, see below"},
    {.key = "aggregator", .type = TRKD_CFG_SECTION,
     .sub = &k_aggregator,
     .help = "see below"},
    {.key = "entities", .type = TRKD_CFG_CUSTOM, TRKD_CFG_AT(trkd_config_t, entities),
     .fn = trkd_config_entities,
     .doc_type = "list, 0..1024", .doc_def = "none",
     .help = "people and assets, see below"},
    {.key = "unknown_tags", .type = TRKD_CFG_SECTION,
     .sub = &k_unknown},
    {.key = "silence_timeout", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_config_t, timeout_s),
     .min = 1, .max = 86400, .def = 30, .unit = "s",
     .help = "an entity not heard for this long has its tracker flushed and freed (an unknown-tag "
             "entity also gives its slot back)"},
    {.key = "memory_max", .type = TRKD_CFG_UINT, TRKD_CFG_AT(trkd_config_t, memory_max_mb),
     .min = 16, .max = 1048576, .def = 512, .unit = "MiB",
     .help = "ceiling for the memory the settings below can need (see \"Memory\"); a configuration beyond "
             "it is refused by `--check-config` and at start, with the need of each part"},
    {.key = "tracker", .type = TRKD_CFG_SECTION,
     .sub = &k_tracker,
     .help = "see below"},
    {.key = "output", .type = TRKD_CFG_SECTION,
     .sub = &k_output,
     .help = "see below"},
    {.key = "learning", .type = TRKD_CFG_SECTION, TRKD_CFG_AT(trkd_config_t, learn),
     .sub = &k_learning,
     .help = "re-learning the radio map from the live data, see below"},
    {.key = "calibration", .type = TRKD_CFG_SECTION, TRKD_CFG_AT(trkd_config_t, calib),
     .sub = &k_calibration,
     .help = "per-tag offsets estimated jointly with the position, see below"},

    {.key = "web", .type = TRKD_CFG_SECTION, TRKD_CFG_AT(trkd_config_t, web),
     .sub = &k_web,
     .doc_def = "off",
     .help = "the live map in the browser, see below"},
};
/* clang-format on */
const trkd_cfg_table_t trkd_config_table = TRKD_CFG_TABLE("top", k_root_rows, -1, trkd_config_check_root);
