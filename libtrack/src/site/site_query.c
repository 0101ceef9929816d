/* Lookups on a loaded site: AP index by id, AP set masks. */
#include <string.h>
#include "trk/compile.h"

trk_status_t trk_site_ap_index(const trk_site_t *site, uint32_t id, uint32_t *index)
{
    uint32_t a;
    if (!site || !index || (site->n_aps && !site->aps))
        return TRK_E_ARG;
    for (a = 0; a < site->n_aps; a++) {
        if (site->aps[a].id == id) {
            *index = a;
            return TRK_OK;
        }
    }
    return TRK_E_NOTFOUND;
}

trk_status_t trk_site_apset_mask(const trk_site_t *site, const char *name, uint32_t *mask,
                                 uint32_t mask_words, uint32_t *n_members)
{
    const trk_plan_t *p;
    uint32_t i, k, words;
    if (!site || !name || !mask || !site->plan)
        return TRK_E_ARG;
    p = site->plan;
    words = ((uint32_t)site->n_aps + 31u) / 32u;
    if (mask_words < words)
        return TRK_E_NOMEM;
    for (i = 0; i < p->n_apsets; i++) {
        const trk_apset_t *set = &p->apsets[i];
        if (strncmp(set->name, name, TRK_NAME_MAX) != 0)
            continue;
        memset(mask, 0, mask_words * sizeof(uint32_t));
        for (k = 0; k < set->count; k++) {
            uint16_t a = p->apset_members[set->first + k];
            mask[a >> 5] |= 1u << (a & 31u);
        }
        if (n_members) {
            uint32_t n = 0;
            for (k = 0; k < site->n_aps; k++)
                n += (mask[k >> 5] >> (k & 31u)) & 1u;
            *n_members = n;
        }
        return TRK_OK;
    }
    if (strcmp(name, "all") == 0) {
        memset(mask, 0, mask_words * sizeof(uint32_t));
        for (k = 0; k < site->n_aps; k++)
            mask[k >> 5] |= 1u << (k & 31u);
        if (n_members)
            *n_members = site->n_aps;
        return TRK_OK;
    }
    return TRK_E_NOTFOUND;
}
