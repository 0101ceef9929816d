/* Struct sizes by name, so bindings that declare the structs themselves (cffi ABI mode) can
 * refuse to run against a library built with different maxima. */
#include <string.h>
#include "trk/tracker.h"
#include "trk/baseline.h"
#include "trk/compile.h"
#include "trk/body.h"

size_t trk_abi_sizeof(const char *type_name)
{
    static const struct {
        const char *name;
        size_t size;
    } tab[] = {
        {"trk_cell_t", sizeof(trk_cell_t)},
        {"trk_ap_t", sizeof(trk_ap_t)},
        {"trk_room_t", sizeof(trk_room_t)},
        {"trk_site_t", sizeof(trk_site_t)},
        {"trk_meas_ap_t", sizeof(trk_meas_ap_t)},
        {"trk_meas_tag_t", sizeof(trk_meas_tag_t)},
        {"trk_meas_t", sizeof(trk_meas_t)},
        {"trk_position_t", sizeof(trk_position_t)},
        {"trk_tracker_cfg_t", sizeof(trk_tracker_cfg_t)},
        {"trk_update_out_t", sizeof(trk_update_out_t)},
        {"trk_baseline_cfg_t", sizeof(trk_baseline_cfg_t)},
        {"trk_fix_t", sizeof(trk_fix_t)},
        {"trk_site_store_t", sizeof(trk_site_store_t)},
        {"trk_plan_t", sizeof(trk_plan_t)},
        {"trk_connector_t", sizeof(trk_connector_t)},
        {"trk_compile_stats_t", sizeof(trk_compile_stats_t)},
        {"trk_body_t", sizeof(trk_body_t)},
        {"trk_body_table_t", sizeof(trk_body_table_t)},
    };
    size_t i;
    if (type_name == NULL) {
        return 0;
    }
    for (i = 0; i < sizeof(tab) / sizeof(tab[0]); i++) {
        if (strcmp(tab[i].name, type_name) == 0) {
            return tab[i].size;
        }
    }
    return 0;
}
