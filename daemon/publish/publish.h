/**
 * @file publish.h
 * @brief All of trackd's publishers behind one interface: what the event loop calls.
 *
 * A trkd_publish_t fans each position (and tag status) out to the publishers the config
 * enables: JSON lines on stdout (out.h), the local socket (sock.h), MQTT (mqtt.h), the live
 * map's event stream (web.h). The JSON object is encoded once (json.h) and the same bytes go
 * to stdout, the socket and the browsers.
 *
 * Event loop contract (single thread, no callbacks into the caller):
 *   n = trkd_publish_pollfds(p, fds + k, cap - k);   // after the caller's own entries
 *   timeout = min(own timeout, trkd_publish_timeout_ms(p));
 *   poll(fds, k + n, timeout);
 *   trkd_publish_handle(p, fds, k + n);              // after EVERY return, timeouts too
 * Publishing calls never block: the socket, MQTT and stdout (out.h) all buffer, bounded.
 */
#ifndef TRKD_PUBLISH_H
#define TRKD_PUBLISH_H

#include <poll.h>
#include <stddef.h>
#include <stdio.h>

#include "json.h"
#include "mqtt.h"
#include "out.h"
#include "position.h"
#include "publog.h"
#include "sock.h"
#include "trk/status.h"
#include "web.h"

typedef struct trkd_publish_cfg {
    FILE *out;                   /**< JSON lines stream (stdout); NULL = no line output. Only
                                       its descriptor is used (written through sink.h, not
                                       stdio) */
    size_t out_buf;              /**< its buffer [bytes]; 0 = TRKD_SINK_DEFAULT_BUF */
    int close_wait_ms;           /**< trkd_publish_close(): longest wait for slow readers */
    const trkd_sock_cfg_t *sock; /**< socket publisher settings; NULL = none */
    const trkd_mqtt_cfg_t *mqtt; /**< MQTT publisher settings; NULL = none */
    const trkd_web_cfg_t *web;   /**< live map server settings; NULL = none */
    trkd_pub_log_t log;          /**< used where sock/mqtt settings have no log of their own */
} trkd_publish_cfg_t;

typedef struct trkd_publish trkd_publish_t;

/**
 * @brief Open the enabled publishers.
 * @param cfg the settings.
 * @param out receives the fan-out.
 * @return TRK_OK; TRK_E_ARG on NULL; otherwise the first error of trkd_sock_open(),
 *         trkd_mqtt_open() or trkd_web_open() (nothing stays open then).
 */
trk_status_t trkd_publish_open(const trkd_publish_cfg_t *cfg, trkd_publish_t **out);

/**
 * @brief Close every publisher (MQTT says "offline" first): pending stdout lines get at most
 *        close_wait_ms to be taken, MQTT about 0.5 s. @param p NULL is ignored.
 */
void trkd_publish_close(trkd_publish_t *p);

/**
 * @brief Make a configured entity known to MQTT discovery before its first position.
 * @param p the fan-out.
 * @param entity entity name.
 * @return TRK_OK (also without MQTT); as trkd_mqtt_announce() otherwise.
 */
trk_status_t trkd_publish_announce(trkd_publish_t *p, const char *entity);

/**
 * @brief Publish one position everywhere.
 * @param p the fan-out.
 * @param pos the position.
 * @return TRK_OK; TRK_E_ARG on NULL or an invalid position; TRK_E_IO when the line could not
 *         be written to the output stream (the other publishers still got it).
 */
trk_status_t trkd_publish_position(trkd_publish_t *p, const trkd_position_t *pos);

/**
 * @brief An entity's tracker was dropped (silence timeout): MQTT state "not_home"
 *        (trkd_mqtt_away()). Nothing is written to stdout or the socket: their consumers see
 *        the positions stop, and the TAG objects say which tags went silent.
 * @param p the fan-out.
 * @param entity entity name.
 * @return TRK_OK (also without MQTT); TRK_E_ARG on NULL or an invalid name.
 */
trk_status_t trkd_publish_away(trkd_publish_t *p, const char *entity);

/**
 * @brief One more line on stdout only (MEASUREMENT objects, which are for debugging).
 * @param p the fan-out.
 * @param line the JSON object without newline.
 * @param len its length.
 * @return TRK_OK (also without stdout); as trkd_out_line() otherwise.
 */
trk_status_t trkd_publish_line(trkd_publish_t *p, const char *line, size_t len);

/**
 * @brief Bytes waiting in the stdout buffer, and its size (a fast replay waits for the
 *        reader instead of dropping lines: nothing live is lost by waiting).
 * @param p the fan-out.
 * @param cap receives the buffer size (0 without stdout); may be NULL.
 * @return pending bytes.
 */
size_t trkd_publish_out_pending(const trkd_publish_t *p, size_t *cap);

/**
 * @brief Publish one tag status everywhere.
 * @param p the fan-out.
 * @param s the status.
 * @return as trkd_publish_position().
 */
trk_status_t trkd_publish_tag(trkd_publish_t *p, const trkd_tag_status_t *s);

/**
 * @brief The pollfd entries of all publishers.
 * @param p the fan-out.
 * @param fds where to write; may be NULL when cap is 0.
 * @param cap entries available; trkd_publish_max_fds() always suffices.
 * @return entries wanted; if above cap, only cap were written.
 */
size_t trkd_publish_pollfds(const trkd_publish_t *p, struct pollfd *fds, size_t cap);

/**
 * @brief Upper bound of trkd_publish_pollfds() for this configuration.
 * @param p the fan-out.
 * @return the bound.
 */
size_t trkd_publish_max_fds(const trkd_publish_t *p);

/**
 * @brief Longest poll() wait before trkd_publish_handle() must run.
 * @param p the fan-out.
 * @return milliseconds, or -1 when no publisher has a timer.
 */
int trkd_publish_timeout_ms(const trkd_publish_t *p);

/**
 * @brief Act on poll() results and timers. Entries of other modules are ignored.
 * @param p the fan-out.
 * @param fds the array given to poll() (may be NULL when n is 0).
 * @param n its length.
 */
void trkd_publish_handle(trkd_publish_t *p, const struct pollfd *fds, size_t n);

/** @brief The socket publisher, or NULL when not enabled. @param p the fan-out. */
trkd_sock_t *trkd_publish_sock(trkd_publish_t *p);

/** @brief The live map server, or NULL when not enabled. @param p the fan-out. */
trkd_web_t *trkd_publish_web(trkd_publish_t *p);

/**
 * @brief A frame of AP @p ap was heard at gateway time @p t_us (the live map's AP status).
 * @param p the fan-out (NULL or without the live map: nothing happens).
 */
void trkd_publish_ap_heard(trkd_publish_t *p, uint32_t ap, int64_t t_us);

/** @brief The MQTT publisher, or NULL when not enabled. @param p the fan-out. */
trkd_mqtt_t *trkd_publish_mqtt(trkd_publish_t *p);

/** @brief The stdout publisher (counters), or NULL when not enabled. @param p the fan-out. */
const trkd_out_t *trkd_publish_out(const trkd_publish_t *p);

#endif /* TRKD_PUBLISH_H */
