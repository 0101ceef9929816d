/**
 * @file cfgtab.h
 * @brief Configuration schemas as tables: one row per key (name, type, place in the
 *        section's struct, range, default, help), one function that applies a table to a
 *        mapping of the document tree (doc.h: YAML or JSON), in the spirit of gpsd's
 *        json_attr_t.
 *
 * Every error has one wording, "file:line: key 'section.key': expected <allowed>, got
 * <what is there>", where <allowed> is the row's range or words ("a value in [0, 60] dB",
 * "an integer in [1, 64]", "true or false", "mean, sqrt or sum") and <what is there> is the
 * text as written ('61') or its kind (a list). Unknown keys: "file:line: key 'section':
 * unknown key 'x' (known: a, b, c)". The same rows print the reference tables of
 * docs/config.md (trkd-cfgdoc), so a key's range, default and meaning are written once.
 *
 * Host code (C99); no allocation. Functions return trk_status_t (TRK_E_FORMAT for document
 * errors, as doc.h).
 */
#ifndef TRKD_CFGTAB_H
#define TRKD_CFGTAB_H

#include <stddef.h>
#include "doc.h"
#include "trk/status.h"

/** What a row's value is in the file, and how it is stored at its offset. */
typedef enum trkd_cfg_type {
    TRKD_CFG_BOOL = 0, /**< true/false into a 4-byte int or uint32_t */
    TRKD_CFG_INT,      /**< integer in [min, max] into a signed field of @c size bytes (4 or 8) */
    TRKD_CFG_UINT,     /**< integer in [min, max] into an unsigned field of @c size bytes */
    TRKD_CFG_DOUBLE,   /**< number in [min, max] into a double (size 8) or float (size 4) */
    TRKD_CFG_MS,       /**< seconds in [min, max] in the file, unsigned milliseconds stored */
    TRKD_CFG_STRING,   /**< text into char[size]; at most @c max characters when max > 0 */
    TRKD_CFG_PATH,     /**< as STRING, then made relative to the file's directory */
    TRKD_CFG_ENUM,     /**< one of @c words; its index into an int/uint32_t */
    TRKD_CFG_SECTION,  /**< a nested map described by @c sub */
    TRKD_CFG_CUSTOM    /**< anything else: @c fn parses the (non-null) value */
} trkd_cfg_type_t;

/** Row flags. */
enum {
    TRKD_CFG_REQUIRED = 1u << 0,  /**< missing or null: "required key missing" */
    TRKD_CFG_NODEF = 1u << 1,     /**< trkd_cfg_defaults() leaves the field (set elsewhere) */
    TRKD_CFG_DEF_OK = 1u << 2,    /**< the default is accepted outside [min, max] (it means "unset") */
    TRKD_CFG_DEF_GIVEN = 1u << 3, /**< the default applies when the section is given; without the
                                       section the field stays 0 (the consumer's own default) */
    TRKD_CFG_MIN_OPEN = 1u << 4   /**< min itself is excluded: (min, max] */
};

struct trkd_cfg_row;
struct trkd_cfg_table;

/**
 * @brief Parses a CUSTOM row's value.
 * @param cx   error context; @param n the value node (present, not null)
 * @param base the section's struct; @param row the row
 * @return TRK_OK, or TRK_E_FORMAT with the message in cx
 */
typedef trk_status_t (*trkd_cfg_fn)(trkd_ctx_t *cx, const trkd_node_t *n, void *base,
                                    const struct trkd_cfg_row *row);

/**
 * @brief Cross-key rules of a section, run after its rows.
 * @param cx error context; @param map the section's map (NULL when the section was absent
 *        and only the defaults apply: then the function is not called); @param base its struct
 */
typedef trk_status_t (*trkd_cfg_check_fn)(trkd_ctx_t *cx, const trkd_node_t *map, void *base);

/** One key. Initialise with designated initialisers and TRKD_CFG_AT(). */
typedef struct trkd_cfg_row {
    const char *key; /**< key in the map */
    trkd_cfg_type_t type;
    size_t off;                       /**< offsetof into the section's struct */
    size_t size;                      /**< sizeof the field */
    double min, max;                  /**< numeric range (STRING: max = longest text, 0 = size-1) */
    double def;                       /**< numeric default (ENUM: index into words) */
    const char *def_str;              /**< STRING/PATH default, NULL = "" */
    const char *const *words;         /**< ENUM (and CUSTOM, for messages/docs): NULL-terminated */
    const struct trkd_cfg_table *sub; /**< SECTION */
    trkd_cfg_fn fn;                   /**< CUSTOM */
    unsigned flags;                   /**< TRKD_CFG_REQUIRED, ... */
    const char *unit;                 /**< "dB", "s", ... for messages and docs; NULL = none */
    const char *doc_type;             /**< docs: type column when the row's own is not telling */
    const char *doc_def;              /**< docs: default column text instead of the value */
    const char *help;                 /**< docs: meaning column (markdown) */
} trkd_cfg_row_t;

/** A section: its rows, where its struct keeps the section's line, its cross checks. */
typedef struct trkd_cfg_table {
    const char *name; /**< docs: marker name ("tracker"); NULL: printed inline in the parent */
    const trkd_cfg_row_t *rows;
    size_t n_rows;
    long line_off;           /**< offsetof an unsigned long line field, -1 = none */
    trkd_cfg_check_fn check; /**< NULL = none */
} trkd_cfg_table_t;

/** Designated initialisers of a row's field: `TRKD_CFG_AT(trkd_config_t, tracker.lag)`. */
#define TRKD_CFG_AT(T, f) .off = offsetof(T, f), .size = sizeof(((T *)0)->f)
/** A table over a row array (not a pointer). */
#define TRKD_CFG_TABLE(name, rows, line_off, check)                                                          \
    {                                                                                                        \
        name, rows, sizeof rows / sizeof rows[0], line_off, check                                            \
    }

/**
 * @brief Applies @p t to the map @p map over the values already in @p base.
 *
 * Unknown keys are refused first, then the rows are applied in table order (absent or null
 * keys keep the value in @p base), then the section's check runs. SECTION rows recurse into
 * the struct at base + off.
 * @param cx error context; @param t table; @param map the section's node (a map, else
 *        "expected a map, got ..."); @param base the section's struct
 * @return TRK_OK; TRK_E_FORMAT with the message in cx
 */
trk_status_t trkd_cfg_apply(trkd_ctx_t *cx, const trkd_cfg_table_t *t, const trkd_node_t *map, void *base);

/**
 * @brief Applies the one row @p row to its key of @p map: the way for loaders whose
 *        structure stays code to read a scalar key with the tables' parse and message.
 * @param cx context; @param row row (its key); @param map the map; @param base the struct
 *        the row's offset is into (a single variable with off 0)
 * @return TRK_OK (also when absent or null: the field keeps its value); TRK_E_FORMAT
 *         ("required key missing" for a REQUIRED row, or the row's message)
 */
trk_status_t trkd_cfg_apply_row(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *map,
                                void *base);

/** @brief The same for a value node @p n itself (not null). */
trk_status_t trkd_cfg_apply_value(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *n,
                                  void *base);

/** @brief Writes every row's default into @p base (recursively; NODEF, DEF_GIVEN and CUSTOM rows are left). */
void trkd_cfg_defaults(const trkd_cfg_table_t *t, void *base);

/** @brief Writes @p row's default into its field at @p field (CUSTOM and SECTION rows: nothing). */
void trkd_cfg_default_field(const trkd_cfg_row_t *row, void *field);

/**
 * @brief The one wording for a value the row does not allow: "expected <allowed>, got <x>".
 * @return TRK_E_FORMAT (for `return trkd_cfg_fail(...)`)
 */
trk_status_t trkd_cfg_fail(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *n);

/**
 * @brief The row's allowed values as words: "a value in [0, 60] dB", "true or false", ...
 * @param row row; @param out,cap buffer (always terminated)
 * @return out
 */
const char *trkd_cfg_allowed(const trkd_cfg_row_t *row, char *out, size_t cap);

/**
 * @brief A plain (unquoted) scalar as a finite number, the parse of every numeric row.
 * @param n node; @param out receives the value
 * @return 0, or -1 when @p n is no such number (nothing written)
 */
int trkd_cfg_number(const trkd_node_t *n, double *out);

/**
 * @brief Makes @p p relative to the directory of @p file (absolute paths, "" and "-" as given).
 * @param file the document's name; @param p path as written; @param out,cap result
 */
void trkd_cfg_path(const char *file, const char *p, char *out, size_t cap);

/** @brief Joins NULL-terminated @p words as "a, b or c" (@p quote: each in backticks). */
const char *trkd_cfg_words(const char *const *words, int quote, char *out, size_t cap);

#endif /* TRKD_CFGTAB_H */
