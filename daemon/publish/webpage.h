/**
 * @file webpage.h
 * @brief The live map's page files (daemon/web/www: index.html, app.js, style.css), read
 *        into memory once at start and served from there (web.h). Only these three names
 *        are ever served, so no request can reach another file.
 */
#ifndef TRKD_WEBPAGE_H
#define TRKD_WEBPAGE_H

#include <stddef.h>

#include "publog.h"
#include "trk/status.h"

/** Largest page file [bytes]. */
#define TRKD_WEBPAGE_MAX_FILE (1u << 20)

typedef struct trkd_webfile {
    const char *url;  /**< request path, "/" for index.html */
    const char *name; /**< file name in the page directory */
    const char *type; /**< Content-Type */
    char *data;
    size_t len;
} trkd_webfile_t;

typedef struct trkd_webpage {
    trkd_webfile_t files[3];
} trkd_webpage_t;

/**
 * @brief Read the three files of @p root.
 * @param p the page (caller memory); @param root the directory; @param log where a failure is told.
 * @return TRK_OK; TRK_E_IO when one is missing, unreadable or over TRKD_WEBPAGE_MAX_FILE
 *         (logged with the path); p is then freed.
 */
trk_status_t trkd_webpage_load(trkd_webpage_t *p, const char *root, const trkd_pub_log_t *log);

/** @brief The file for request path @p url ("/index.html" is "/"), or NULL. */
const trkd_webfile_t *trkd_webpage_find(const trkd_webpage_t *p, const char *url);

/** @brief Free the file contents (a zeroed page is fine). */
void trkd_webpage_free(trkd_webpage_t *p);

#endif /* TRKD_WEBPAGE_H */
