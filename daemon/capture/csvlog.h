/* CSV measurement logs read through the capture reader (csvlog.c); private to capture.c. */
#ifndef TRKD_CSVLOG_H
#define TRKD_CSVLOG_H

#include "capture.h"

/** 1 when a file that is not a capture should be read as a CSV log: its name ends in
 *  ".csv" (any case) or its first line holds a comma. */
int trkd_csvlog_detect(const char *path, const char *first_line);

/** Sets up CSV mode with r->buf holding line 1: the header gets the one source csv0. */
trk_status_t trkd_csvlog_open(trkd_capture_reader_t *r, char *err, size_t errlen);

/** The next record of a CSV log (see trkd_capture_next()). */
trk_status_t trkd_csvlog_next(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, char *err, size_t errlen);

/* Shared with capture.c: "file:line: what" into err; one line into r->buf (1 line, 0 EOF,
 * -1 too long, -2 read error). */
trk_status_t trkd_capture_fail_(const trkd_capture_reader_t *r, char *err, size_t errlen, trk_status_t st,
                                const char *fmt, ...) __attribute__((format(printf, 5, 6)));
int trkd_capture_read_line_(trkd_capture_reader_t *r);

#endif /* TRKD_CSVLOG_H */
