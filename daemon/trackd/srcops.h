/**
 * @file srcops.h
 * @brief The kinds of input behind one interface (in the spirit of the adapters' trka_adapter_t):
 *        how a source of each type opens, reads, closes and behaves after a loss, so the app
 *        (app.c) and the event loop (loop.c) handle every source the same way.
 *
 * A new kind of input (a TCP/ser2net stream, an MQTT feed) is one more row here plus its
 * configuration keys; the loop needs no change as long as it has a file descriptor to poll.
 */
#ifndef TRKD_SRCOPS_H
#define TRKD_SRCOPS_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "config.h"

struct trkd_app;
struct trkd_source;

/** The source is reopened every TRKD_RETRY_US after it is lost (a port unplugged). */
#define TRKD_SRCF_REOPEN 0x01u
/** End of file ends the source for good (stdin); otherwise it counts as a loss. */
#define TRKD_SRCF_FINAL_EOF 0x02u
/** The source has a device name worth logging and recording (a port, an interface). */
#define TRKD_SRCF_DEVICE 0x04u
/** trackd does not read it: the replay driver feeds its bytes (a capture's source). */
#define TRKD_SRCF_FED 0x08u
/** It delivers decoded reports, not bytes (an MQTT source): no adapter, and nothing of it
 *  goes into a recording (whose sources are byte streams). */
#define TRKD_SRCF_REPORTS 0x10u

/** Result of a read that gave no byte: nothing there now (try at the next readiness). */
#define TRKD_READ_NONE 0
/** ... the error in errno (the source is lost). */
#define TRKD_READ_ERROR (-1)
/** ... end of input. */
#define TRKD_READ_EOF (-2)

typedef struct trkd_source_ops {
    const char *name; /**< the type as the log names it: "serial", "can", "stdin", "capture" */
    unsigned flags;   /**< TRKD_SRCF_* */
    unsigned burst;   /**< reads per readiness at most (a busy CAN bus cannot starve the rest) */
    /**
     * Opens the input and sets s->fd (and s->how). NULL for fed sources.
     * @return TRK_OK; TRK_E_IO (retried if TRKD_SRCF_REOPEN); TRK_E_CONFIG (never retried:
     *         not a port at all); TRK_E_UNSUPPORTED (this kernel cannot); message in err
     */
    trk_status_t (*open)(struct trkd_app *a, struct trkd_source *s, char *err, size_t errlen);
    /** After a successful open (the adapter's start sequence), or NULL. */
    void (*started)(struct trkd_source *s);
    /**
     * Reads what is there into buf.
     * @return bytes (> 0), TRKD_READ_NONE, TRKD_READ_ERROR (errno set) or TRKD_READ_EOF
     */
    ssize_t (*read)(struct trkd_source *s, int64_t now_us, uint8_t *buf, size_t cap);
    /** Closes it (s->fd becomes -1). */
    void (*close)(struct trkd_source *s);
    /** poll() events wanted while open (a protocol with its own output: POLLOUT as well), or
     *  NULL for POLLIN. */
    short (*events)(const struct trkd_source *s);
    /**
     * Instead of read: called after every poll() return while open, with the descriptor's
     * revents (0 on a timeout; the loop then wakes at least every second), for a protocol
     * with timers of its own (keepalive, silent gateways). NULL for plain byte streams.
     * @return NULL, or why the source is lost (the loop calls trkd_app_lost())
     */
    const char *(*service)(struct trkd_source *s, short revents, int64_t now_us);
    /** Frees what the source keeps across reopenings (at the daemon's end), or NULL. */
    void (*destroy)(struct trkd_source *s);
    /** Logs the source's own counters (trkd_app_stats()), or NULL: the parser's are logged. */
    void (*stats)(const struct trkd_source *s);
} trkd_source_ops_t;

/** @brief The operations of a source type (every trkd_src_type_t but TRKD_SRC_REPLAY, which
 *         becomes one fed source per capture source). NULL for REPLAY. */
const trkd_source_ops_t *trkd_source_ops(trkd_src_type_t type);

#endif /* TRKD_SRCOPS_H */
