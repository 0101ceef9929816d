/* Inside trackd's config parser: the schema tables (config_tab.c), the cross-key rules and
 * the parsers of the keys no table row type describes (config_rules.c, config.c). */
#ifndef TRKD_CONFIG_INT_H
#define TRKD_CONFIG_INT_H

#include "cfgtab.h"
#include "config.h"

/** The whole file: the top-level rows and, through SECTION rows, every section. */
extern const trkd_cfg_table_t trkd_config_table;
/** One `sources:` entry, one `entities:` entry, one tag of an entity (config.c). */
extern const trkd_cfg_table_t trkd_config_source_table;
extern const trkd_cfg_table_t trkd_config_entity_table;
extern const trkd_cfg_table_t trkd_config_tag_table;

/* CUSTOM rows (config.c): `sources:`, `entities:`. */
trk_status_t trkd_config_sources(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row);
trk_status_t trkd_config_entities(trkd_ctx_t *cx, const trkd_node_t *n, void *base,
                                  const trkd_cfg_row_t *row);
/* CUSTOM rows (config_rules.c): `log.level` (case-insensitive, "warn" too), `output.kinds`. */
trk_status_t trkd_config_log_level(trkd_ctx_t *cx, const trkd_node_t *n, void *base,
                                   const trkd_cfg_row_t *row);
trk_status_t trkd_config_kinds(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row);

/* Cross-key rules of the sections (config_rules.c; config.c for the top level). */
trk_status_t trkd_config_check_root(trkd_ctx_t *cx, const trkd_node_t *map, void *base);
trk_status_t trkd_config_check_aggregator(trkd_ctx_t *cx, const trkd_node_t *map, void *base);
trk_status_t trkd_config_check_tracker(trkd_ctx_t *cx, const trkd_node_t *map, void *base);
trk_status_t trkd_config_check_socket(trkd_ctx_t *cx, const trkd_node_t *map, void *base);
trk_status_t trkd_config_check_mqtt(trkd_ctx_t *cx, const trkd_node_t *map, void *base);
trk_status_t trkd_config_check_learning(trkd_ctx_t *cx, const trkd_node_t *map, void *base);
trk_status_t trkd_config_check_web(trkd_ctx_t *cx, const trkd_node_t *map, void *base);

/* The MQTT source's keys and output.mqtt.raw_reports (config_mqttsrc.c). */
/**
 * @brief Parses a `sources:` entry of type mqtt into c->sources[idx] (config_mqttsrc.c).
 * @return TRK_OK; TRK_E_FORMAT with "file:line: key 'sources[i].x': ..." in the context
 */
trk_status_t trkd_config_mqtt_source(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n, unsigned idx);

/**
 * @brief Parses `output.mqtt.raw_reports` (@p n may be NULL: absent) into c->raw
 *        (config_mqttsrc.c).
 * @return TRK_OK; TRK_E_FORMAT with "file:line: key 'output.mqtt.raw_reports.x': ..."
 */
trk_status_t trkd_config_raw_reports(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n);

#endif /* TRKD_CONFIG_INT_H */
