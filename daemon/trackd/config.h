/**
 * @file config.h
 * @brief trackd's configuration: the YAML file (docs/config.md) parsed into plain structs.
 *
 * Every error names the file, the line and the key ("trackd.yaml:12: sources[1].baud: ...").
 * Paths in the file (site, replay captures, record) are relative to the file's directory.
 */
#ifndef TRKD_CONFIG_H
#define TRKD_CONFIG_H

#include <stddef.h>
#include <stdint.h>
#include "config_mqtt.h"
#include "registry.h"
#include "trk/tracker.h"
#include "trk/status.h"

#define TRKD_MAX_SOURCES 32
#define TRKD_MAX_ENTITIES 1024
#define TRKD_NAME_MAX 32
#define TRKD_PATH_MAX 512
/** Most socket clients at once (trackd's poll set reserves room for them, loop.c). */
#define TRKD_SOCK_MAX_CLIENTS 64

typedef enum trkd_src_type {
    TRKD_SRC_SERIAL = 0,
    TRKD_SRC_CAN,
    TRKD_SRC_STDIN,
    TRKD_SRC_REPLAY,
    TRKD_SRC_CAPTURED, /**< one source of a replayed capture (made at run time) */
    TRKD_SRC_MQTT      /**< raw reports of other gateways through a broker (mqttsrc.h) */
} trkd_src_type_t;

/** One entry of `sources:`. */
typedef struct trkd_source_cfg {
    char name[TRKD_NAME_MAX];
    trkd_src_type_t type;
    char device[TRKD_PATH_MAX];  /**< serial device, CAN interface, or replay file */
    int usb_vid, usb_pid;        /**< serial: pick the port by USB id instead (0 = not set) */
    char usb_serial[64];         /**< ... and by USB serial number ("" = any) */
    char adapter[TRKD_NAME_MAX]; /**< adapter name (trka_adapter_find) */
    uint32_t ap;
    int has_ap;
    uint32_t baud;           /**< 0: the adapter's default */
    char framing[8];         /**< "8N1" */
    int channel;             /**< 0: leave the sniffer's channel alone */
    double speed;            /**< replay: 0 = as fast as possible, 1 = real time, x = factor */
    trkd_mqttsrc_cfg_t mqtt; /**< type mqtt */
    unsigned long line;      /**< line of the entry in the config, for messages */
} trkd_source_cfg_t;

/** `learning:` (docs/config.md, docs/learning.md): re-learning the radio map on line. */
typedef struct trkd_learn_cfg {
    int enable;
    char output[TRKD_PATH_MAX]; /**< learned site file, written atomically on a switch;
                                       default `<calibration.state_dir>/learned.site` */
    int resume;                 /**< 1: start from `output` if it was learned from this site */
    double every_s;             /**< re-learn period [s] */
    int blocking;               /**< 1: learn on the loop's thread (mode: blocking) */
    unsigned min_meas;          /**< training measurements needed before a re-learn */
    unsigned max_meas;          /**< measurements kept (oldest dropped) */
    double chunk_s;             /**< length of the train/held-back chunks [s] */
    unsigned holdback_every;    /**< every n-th chunk is held back for validation */
    double min_gain;            /**< relative held-back score gain needed to switch */
    int calib;                  /**< trkd_calib_method_t: 0 none, 1 shift, 2 linear */
    unsigned iterations;        /**< learning iterations at most */
    double max_mean_offset_db;  /**< offset guard on the mean |offset| [dB], 0 = off */
    double max_offset_db;       /**< offset guard on the largest |offset| [dB], 0 = off */
    double zone_m;              /**< automatic zones for cells outside rooms [m], 0 = off */
    unsigned long line;         /**< line of `learning:`, for messages */
} trkd_learn_cfg_t;

/** `calibration:` (docs/config.md): per-tag offsets estimated jointly with the position. */
typedef struct trkd_calib_cfg {
    int joint;                     /**< mode: 0 none (the mismatch warning only), 1 joint */
    char state_dir[TRKD_PATH_MAX]; /**< state directory (tag offsets), "" = not persisted */
    double warn_db;                /**< warn when a tag's offset exceeds this [dB] */
    unsigned warn_windows;         /**< ... after this many windows */
    unsigned refine_every;         /**< joint: after 30 windows, refine every this many windows (60) */
    double save_every_s;           /**< state written at most this often [s] */
    double sensitivity_dbm;        /**< the receivers' sensitivity in raw readings [dBm], -1000 = unknown */
    unsigned strongest;            /**< readings per window the estimate uses, 0 = all */
    int node_reports;              /**< frames from site APs are node-to-node readings (nodecal.h) */
    double node_fit_every_s;       /**< node-to-node fit period [s] */
    int node_slope;                /**< also fit each AP's slope */
    unsigned long line;            /**< line of `calibration:`, for messages */
} trkd_calib_cfg_t;

/** `web:` (docs/config.md): the live map served over HTTP (daemon/publish/web.h). */
typedef struct trkd_web_conf {
    int enable;               /**< serve the page (off by default) */
    char addr[64];            /**< IPv4 listen address ("127.0.0.1") */
    int port;                 /**< TCP port (8080; 0 = any free port, logged) */
    char token[129];          /**< access token, "" = none */
    char root[TRKD_PATH_MAX]; /**< page directory, "" = found at run time (web.h) */
    unsigned max_clients;     /**< live map streams at once */
    unsigned client_buf;      /**< event buffer per stream [bytes] */
    unsigned long line;       /**< line of `web:`, for messages */
} trkd_web_conf_t;

/** The whole configuration. */
typedef struct trkd_config {
    char path[TRKD_PATH_MAX]; /**< the file it came from */
    char site[TRKD_PATH_MAX]; /**< compiled site file, "" = none (measurements only) */
    unsigned n_sources;
    trkd_source_cfg_t sources[TRKD_MAX_SOURCES];
    unsigned n_entities;
    trkd_entity_cfg_t *entities; /**< [n_entities], heap */
    int track_unknown;
    unsigned max_unknown;
    double window_s, grace_s, timeout_s, dedup_s;
    int combine;          /**< trkd_combine_t (agg.h): aggregator.combine */
    double packet_gap_s;  /**< aggregator.packet_gap */
    unsigned aps_per_tag; /**< aggregator.aps_per_tag: sizes the shared window pool (registry.h) */
    trk_tracker_cfg_t tracker;
    int body_model;             /**< trk_body_model_t: none, ou, table (parametric default) */
    float body_comp_db;         /**< eq. 3.8 compensation range [dB] (model ou) */
    int out_stdout;             /**< JSON lines on stdout */
    int out_measurements;       /**< also MEASUREMENT objects on stdout (debug) */
    int out_rt, out_smoothed;   /**< which kinds are published */
    unsigned out_stdout_buf;    /**< stdout buffer [bytes] (output.stdout_buffer) */
    unsigned out_exit_wait_ms;  /**< at exit, longest wait for a slow reader per output */
    char record[TRKD_PATH_MAX]; /**< capture file to record into, "" = none */
    char pcap[TRKD_PATH_MAX];   /**< pcapng export of every decoded frame, "" = none */
    char command[1024];         /**< the command line (main.c), for a recording's header */
    int log_level;              /**< trkd_log_level_t */
    unsigned memory_max_mb;     /**< refuse settings needing more (budget.h) [MiB] */
    /* publishers beyond stdout (daemon/publish) */
    char sock_path[TRKD_PATH_MAX];
    int sock_tcp_port;         /**< 0 = off */
    char sock_tcp_addr[64];    /**< IPv4 listen address, "" = 127.0.0.1 */
    unsigned sock_max_clients; /**< 0 = the publisher's default */
    unsigned sock_client_buf;  /**< bytes per client, 0 = the publisher's default */
    char mqtt_host[256];
    int mqtt_port;
    char mqtt_prefix[64];
    char mqtt_user[64], mqtt_password[128];
    char mqtt_cafile[TRKD_PATH_MAX];
    char mqtt_capath[TRKD_PATH_MAX];
    char mqtt_certfile[TRKD_PATH_MAX], mqtt_keyfile[TRKD_PATH_MAX];
    char mqtt_client_id[64]; /**< "" = trackd-<node_id> */
    char mqtt_node_id[64];   /**< "" = trackd */
    int mqtt_discovery;
    int mqtt_qos;            /**< 0 or 1 */
    int mqtt_keepalive_s;    /**< 0 = the publisher's default (15) */
    int mqtt_persistent;     /**< 1: clean_session false, QoS 1 messages redelivered */
    unsigned mqtt_queue_max; /**< 0 = the publisher's default (256) */
    unsigned mqtt_backoff_min_ms, mqtt_backoff_max_ms; /**< 0 = defaults (1 s, 60 s) */
    trkd_rawpub_cfg_t raw;                             /**< output.mqtt.raw_reports */
    trkd_learn_cfg_t learn;
    trkd_calib_cfg_t calib;
    trkd_web_conf_t web;
} trkd_config_t;

/** @brief Fills @p c with the defaults documented in docs/config.md. */
void trkd_config_defaults(trkd_config_t *c);

/**
 * @brief Parses a config file over the defaults.
 * @param c      config to fill (trkd_config_defaults() is applied first)
 * @param path   file
 * @param err    receives "file:line: key: what" on error
 * @param errlen size of err
 * @return TRK_OK; TRK_E_IO (cannot read); TRK_E_FORMAT (not YAML); TRK_E_CONFIG (a key is
 *         unknown, has the wrong type, is out of range, or the combination is invalid).
 */
trk_status_t trkd_config_load(trkd_config_t *c, const char *path, char *err, size_t errlen);

/**
 * @brief The same from memory (the fuzz target; relative paths are relative to the
 *        directory part of @p name). @param name used in messages. @return as above.
 */
trk_status_t trkd_config_parse(trkd_config_t *c, const char *name, const char *data, size_t len, char *err,
                               size_t errlen);

/** @brief Checks cross-field rules (also after command-line overrides). Same errors. */
trk_status_t trkd_config_check(const trkd_config_t *c, char *err, size_t errlen);

/** @brief Frees the heap parts. Safe on a defaulted config. */
void trkd_config_free(trkd_config_t *c);

/** @brief Name of a source type as in the file ("serial", "can", "stdin", "replay"). */
const char *trkd_src_type_name(trkd_src_type_t t);

#endif /* TRKD_CONFIG_H */
