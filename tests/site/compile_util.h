/* Compile a plan into a malloc()ed workspace (tests may allocate; the library does not). */
#ifndef TRK_TEST_COMPILE_UTIL_H
#define TRK_TEST_COMPILE_UTIL_H

#include <stdlib.h>
#include "trk/compile.h"

static inline void *compile_or_die(const trk_plan_t *p, trk_site_store_t *st)
{
    size_t need = 0;
    void *ws;
    if (trk_site_compile_size(p, &need) != TRK_OK)
        return NULL;
    ws = malloc(need);
    if (!ws)
        return NULL;
    if (trk_site_compile(p, ws, need, st, NULL) != TRK_OK) {
        free(ws);
        return NULL;
    }
    return ws;
}

/* Is b in the reach list of a? */
static inline int reaches(const trk_site_t *s, uint32_t a, uint32_t b)
{
    uint32_t k;
    for (k = s->reach_off[a]; k < s->reach_off[a + 1]; k++)
        if (s->reach_idx[k] == b)
            return 1;
    return 0;
}

#endif
