/**
 * @file emit.h
 * @brief Where trackd's results go: positions through the publishers of daemon/publish
 *        (JSON lines on stdout by default, the local socket, MQTT), and, for debugging and
 *        the regression tests, the aggregator's measurements on stdout.
 */
#ifndef TRKD_EMIT_H
#define TRKD_EMIT_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "config.h"
#include "mqtt.h"
#include "pcapng.h"
#include "recfile.h"
#include "registry.h"
#include "sock.h"
#include "trk/meas.h"
#include "trk/site.h"
#include "trka/frame.h"

struct trkd_publish;
struct trkd_position;

typedef struct trkd_emit {
    FILE *out;                   /**< JSON lines stream (stdout), NULL = no stdout output; written
                               through the publishers' bounded buffer, never blocking */
    size_t out_buf;              /**< that buffer [bytes] (output.stdout_buffer); 0 = default */
    int close_wait_ms;           /**< at exit, the longest wait for slow readers of each output */
    trkd_sock_stats_fn stats_fn; /**< the socket's STATS replies (stats.h), NULL = none */
    void *stats_user;
    int measurements;       /**< also write MEASUREMENT objects */
    int rt, smoothed;       /**< kinds published */
    const trk_site_t *site; /**< the loaded site for the live map's /site.json, NULL = none */
    struct trkd_publish *pub;
    trkd_recfile_t *pcap; /**< pcapng export file, NULL = none */
    trkd_pcapng_t pcapw;  /**< its writer (formats into pcap's record stream) */
    uint64_t positions;   /**< positions published */
    uint64_t meas;        /**< measurements written */
    uint64_t errors;      /**< lines that could not be written or were dropped */
} trkd_emit_t;

/**
 * @brief Opens the publishers the config enables (the live map with em->site's geometry) and
 *        announces the configured entities (MQTT discovery).
 * @return TRK_OK or the publisher's error (logged).
 */
trk_status_t trkd_emit_open(trkd_emit_t *em, const trkd_config_t *cfg);

/**
 * @brief The MQTT publisher settings of a config (strings point into @p cfg). Position kinds:
 *        the config's output.kinds, so smoothed positions reach MQTT when they are enabled.
 * @param cfg the configuration
 * @param mc  receives the settings (log callback not set)
 */
void trkd_emit_mqtt_cfg(const trkd_config_t *cfg, trkd_mqtt_cfg_t *mc);

/**
 * @brief The socket publisher settings of a config (strings point into @p cfg).
 * @param cfg the configuration
 * @param sc  receives the settings (log callback not set)
 */
void trkd_emit_sock_cfg(const trkd_config_t *cfg, trkd_sock_cfg_t *sc);

/**
 * @brief Opens the pcapng export (config output.pcap / --pcap) for trkd_emit_frame().
 * @param em   the outputs
 * @param path file to create (truncated)
 * @return TRK_OK; TRK_E_IO when it cannot be created or written (logged).
 */
trk_status_t trkd_emit_pcap_open(trkd_emit_t *em, const char *path);

/**
 * @brief Appends one decoded frame to the pcapng export (if open). The packet time is the
 *        gateway clock @p now_us (the capture's time during a fast replay). A write error is
 *        logged once and stops the export at the last whole block; tracking goes on.
 *        The MPDU is the one the sniffer reported when the adapter has it
 *        (trkd_pcapng_write_heard()): call this from @p p's frame callback.
 * @param em     the outputs
 * @param p      the parser delivering @p f
 * @param f      the frame as decoded, with the port's fixed AP filled in when it has one
 * @param now_us gateway time [us since epoch]
 */
void trkd_emit_frame(trkd_emit_t *em, const trka_parser_t *p, const trka_frame_t *f, int64_t now_us);

/**
 * @brief An entity's tracker was dropped after the silence timeout: MQTT state not_home.
 * @param em     the outputs
 * @param entity entity name
 */
void trkd_emit_away(trkd_emit_t *em, const char *entity);

/** @brief The publishers' log callback (publog.h) writing through trackd's logger. */
void trkd_emit_publog(void *user, trkd_log_level_t level, const char *msg);

/** @brief 1 while the pcapng export takes frames. */
int trkd_emit_pcap_on(const trkd_emit_t *em);

/** @brief Once per second of gateway time: flush the export's batch to its file. */
void trkd_emit_tick(trkd_emit_t *em, int64_t now_us);

/** @brief Closes the publishers (MQTT says offline) and the pcapng export. */
void trkd_emit_close(trkd_emit_t *em);

/** @brief A frame of AP @p ap was heard at gateway time @p now_us (the live map's AP status). */
void trkd_emit_ap_heard(trkd_emit_t *em, uint32_t ap, int64_t now_us);

/** @brief Publishes one position (if its kind is enabled). */
void trkd_emit_position(trkd_emit_t *em, const struct trkd_position *p);

/**
 * @brief Publishes a configured tag's new state (TAG object, MQTT).
 * @param state trkd_tag_state_t value (reporting, silent, never_seen).
 */
void trkd_emit_tag(trkd_emit_t *em, const trkd_entity_t *e, unsigned slot, int state, int64_t now_us);

/**
 * @brief Writes {"class":"MEASUREMENT","entity":..,"t":..,"tags":[{"tag":..,"body":..,
 *        "aps":[[ap,rss],..]},..]} with RSS to 2 decimals, strongest AP first, t in seconds
 *        with 3 decimals (also before 1970), strings JSON-escaped (cJSON).
 */
void trkd_emit_meas(trkd_emit_t *em, const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m);

/**
 * @brief Bytes waiting for the stdout reader and the buffer's size (a fast replay waits while
 *        more than half of it is pending, instead of dropping lines).
 * @param cap receives the buffer size, 0 without stdout.
 */
size_t trkd_emit_out_pending(const trkd_emit_t *em, size_t *cap);

/** @brief The publishers' poll entries (see publish.h); @return entries written. */
size_t trkd_emit_pollfds(const trkd_emit_t *em, struct pollfd *fds, size_t cap);

/** @brief Longest poll wait the publishers allow [ms], -1 for none. */
int trkd_emit_timeout_ms(const trkd_emit_t *em);

/** @brief Lets the publishers act on poll results and their timers. */
void trkd_emit_handle(trkd_emit_t *em, const struct pollfd *fds, size_t n);

#endif /* TRKD_EMIT_H */
