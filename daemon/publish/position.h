/**
 * @file position.h
 * @brief The published position: what trackd tells the world, in every publisher.
 *
 * One record per entity per update and kind. Field names are the project's names
 * (position {entity, t, x, y, room, heading, kind: rt | smoothed}, docs/design.md); the JSON
 * object (docs/output-format.md) uses exactly these names, with "class":"POSITION".
 */
#ifndef TRKD_POSITION_H
#define TRKD_POSITION_H

#include <stddef.h>
#include <stdint.h>

#define TRKD_ENTITY_NAME_MAX 64
#define TRKD_ROOM_NAME_MAX 32

typedef enum trkd_kind {
    TRKD_KIND_RT = 0,      /**< real-time: end of the best path at this update */
    TRKD_KIND_SMOOTHED = 1 /**< fixed-lag smoothed ("Viterbi") position for time t */
} trkd_kind_t;

typedef struct trkd_position {
    char entity[TRKD_ENTITY_NAME_MAX]; /**< entity id from the config (or "tag-0x11f4" for unknown tags) */
    int64_t t_us;                      /**< time the position refers to [us since epoch, gateway clock] */
    trkd_kind_t kind;
    float x, y;                    /**< site coordinates [m] */
    uint8_t floor;                 /**< floor index */
    char room[TRKD_ROOM_NAME_MAX]; /**< room name, "" when the cell has no room */
    float heading_deg;             /**< 0..360, 0 = +x (east), counter-clockwise; NaN when unknown */
    float cost;                    /**< path cost per update of the best path (MSE, dB^2) */
    uint8_t n_tags;                /**< tags of the entity that reported in this update */
    uint8_t n_aps;                 /**< (tag, AP) pairs used in this update */
} trkd_position_t;

/** What trackd knows about one configured tag of an entity (the TAG class). */
typedef enum trkd_tag_state {
    TRKD_TAG_REPORTING = 0, /**< heard within the silence timeout */
    TRKD_TAG_SILENT = 1,    /**< heard before, but not within the silence timeout */
    TRKD_TAG_NEVER_SEEN = 2 /**< configured, never heard since trackd started: flagged so a
                                  dead battery or a wrong id in the config gets noticed */
} trkd_tag_state_t;

/** A tag status record, published when a tag changes state (not per update). */
typedef struct trkd_tag_status {
    char entity[TRKD_ENTITY_NAME_MAX]; /**< entity the tag belongs to ("" for unknown tags) */
    uint64_t tag;                      /**< tag address (802.15.4 source address) */
    uint8_t tag_mode;                  /**< 16 (short) or 64 (extended), as trka_frame_t::tag_mode */
    trkd_tag_state_t state;
    int64_t t_us;         /**< time of this status [us since epoch, gateway clock] */
    int64_t last_seen_us; /**< last time the tag was heard [us since epoch]; 0 = never */
} trkd_tag_status_t;

#endif /* TRKD_POSITION_H */
