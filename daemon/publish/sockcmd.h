/**
 * @file sockcmd.h
 * @brief The socket protocol's client commands (protocol 1.1): one command per line.
 *
 * A line is a command word, optionally in gpsd's style `?WORD;`, with blanks around it
 * ignored. Words: `STATS` (reply: a STATS object, docs/output-format.md) and `VERSION` (the
 * VERSION object again). Anything else gets an ERROR object; an empty line nothing. The
 * parser is separate from the socket code so it can be fuzzed alone (fuzz/).
 */
#ifndef TRKD_SOCKCMD_H
#define TRKD_SOCKCMD_H

#include <stddef.h>

/** Longest command line a client may send; longer ones are discarded with an ERROR. */
#define TRKD_SOCKCMD_LINE_MAX 256

typedef enum trkd_sockcmd {
    TRKD_SOCKCMD_NONE = 0, /**< empty line */
    TRKD_SOCKCMD_STATS,
    TRKD_SOCKCMD_VERSION,
    TRKD_SOCKCMD_UNKNOWN
} trkd_sockcmd_t;

/**
 * @brief Classify one line (without its newline; may hold any bytes, NULs included).
 * @param line the bytes; may be NULL when len is 0.
 * @param len their count.
 */
trkd_sockcmd_t trkd_sockcmd_parse(const char *line, size_t len);

#endif /* TRKD_SOCKCMD_H */
