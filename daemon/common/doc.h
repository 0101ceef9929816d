/**
 * @file doc.h
 * @brief A small read-only document tree (maps, sequences, scalars) over libyaml, with the
 *        line/column of every node and its key path, so every error names
 *        file:line: key 'walls[3].material'. libyaml parses JSON too (JSON is YAML 1.2 flow
 *        style; note tabs are not allowed as indentation).
 *
 * Host code (C11). Errors are written into a caller buffer; functions return trk_status_t
 * (TRK_E_FORMAT for bad documents, TRK_E_IO for unreadable files, TRK_E_ARG for NULLs).
 */
#ifndef TRKD_DOC_H
#define TRKD_DOC_H

#include <stddef.h>
#include <stdint.h>
#include "trk/status.h"

typedef enum trkd_node_kind { TRKD_SCALAR = 0, TRKD_SEQ = 1, TRKD_MAP = 2 } trkd_node_kind_t;

typedef struct trkd_node {
    trkd_node_kind_t kind;
    unsigned line;            /**< 1-based line of the node's start */
    unsigned col;             /**< 1-based column */
    char *path;               /**< key path from the root: "walls[3].material"; "" for root */
    char *text;               /**< scalar: value (NUL-terminated); else NULL */
    int quoted;               /**< scalar: written in quotes (a JSON string) */
    size_t n;                 /**< seq: items; map: pairs */
    struct trkd_node **items; /**< seq items, or map values (in document order) */
    char **keys;              /**< map keys (NULL for seq) */
} trkd_node_t;

typedef struct trkd_doc {
    char *name;        /**< file name used in messages */
    trkd_node_t *root; /**< never NULL after a successful parse */
} trkd_doc_t;

/** Error context: the document and the caller's message buffer. */
typedef struct trkd_ctx {
    const trkd_doc_t *doc;
    char *err;
    size_t errlen;
} trkd_ctx_t;

/**
 * @brief Parse YAML or JSON text.
 * @param name name for messages; @param data,len text
 * @param out receives the document (free with trkd_doc_free)
 * @param err,errlen message buffer: "name:line:col: syntax error: <libyaml problem>"
 * @return TRK_OK; TRK_E_ARG; TRK_E_FORMAT (syntax error, empty document, duplicate key,
 *         non-scalar key, anchors/aliases); TRK_E_NOMEM when malloc fails
 */
trk_status_t trkd_doc_parse(const char *name, const char *data, size_t len, trkd_doc_t **out, char *err,
                            size_t errlen);

/** @brief Read and parse a file; messages name @p path. TRK_E_IO: "path: cannot open: ..." */
trk_status_t trkd_doc_load(const char *path, trkd_doc_t **out, char *err, size_t errlen);

/**
 * @brief Read a whole file into a malloc()ed buffer (host helper shared by the loaders).
 * @param path file; @param len receives the byte count
 * @return the buffer (free() it), or NULL with "path: cannot open: <reason>" in err
 */
char *trkd_read_file(const char *path, size_t *len, char *err, size_t errlen);

/** @brief Free a document (NULL is fine). */
void trkd_doc_free(trkd_doc_t *doc);

/** @brief Value of @p key in map @p map, or NULL (also NULL if map is not a map). */
const trkd_node_t *trkd_map_get(const trkd_node_t *map, const char *key);

/** @brief Is the node a YAML/JSON null (plain "null", "~" or empty)? NULL counts as null. */
int trkd_is_null(const trkd_node_t *n);

/**
 * @brief Write "file:line: key 'path': <message>" (root: "file:line: <message>").
 * @return TRK_E_FORMAT always, so callers can `return trkd_fail(...)`
 */
trk_status_t trkd_fail(trkd_ctx_t *cx, const trkd_node_t *n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/** @brief "file:line: key 'path.key': required key missing" (line of @p map). @return TRK_E_FORMAT */
trk_status_t trkd_fail_missing(trkd_ctx_t *cx, const trkd_node_t *map, const char *key);

/** @brief Require kind @p kind: "expected a map|list|scalar". */
trk_status_t trkd_expect(trkd_ctx_t *cx, const trkd_node_t *n, trkd_node_kind_t kind);

/** @brief Every key of @p map must be in the NULL-terminated list: "unknown key 'x' (known: a, b)". */
trk_status_t trkd_check_keys(trkd_ctx_t *cx, const trkd_node_t *map, const char *const *allowed);

/** @brief Scalar to finite double: "expected a number, got 'abc'". */
trk_status_t trkd_node_double(trkd_ctx_t *cx, const trkd_node_t *n, double *out);
/** @brief Scalar to integer in [lo, hi]: "expected an integer in [lo, hi], got 'x'". */
trk_status_t trkd_node_int(trkd_ctx_t *cx, const trkd_node_t *n, int64_t lo, int64_t hi, int64_t *out);
/** @brief Scalar text: "expected a string". */
trk_status_t trkd_node_string(trkd_ctx_t *cx, const trkd_node_t *n, const char **out);
/** @brief true/false: "expected true or false, got 'x'". */
trk_status_t trkd_node_bool(trkd_ctx_t *cx, const trkd_node_t *n, int *out);

/**
 * @brief Optional/required member getters. A missing or null member gives @p def when
 *        !required, or "file:line: key 'path.key': required key missing" (line of the map).
 */
trk_status_t trkd_get_double(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required,
                             double def, double *out);
trk_status_t trkd_get_int(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required, int64_t lo,
                          int64_t hi, int64_t def, int64_t *out);
trk_status_t trkd_get_string(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required,
                             const char *def, const char **out);
trk_status_t trkd_get_bool(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required, int def,
                           int *out);
/** @brief Required member of a given kind (missing: "required key missing"). */
trk_status_t trkd_get_node(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, trkd_node_kind_t kind,
                           int required, const trkd_node_t **out);

#endif /* TRKD_DOC_H */
