/* The fixture of the learning API's argument tests (args_fixture.h). */
#include <stdint.h>
#include <string.h>

#include "args_fixture.h"

lf_site_t g_site;

int16_t *map_alias(const trk_site_t *s)
{
    int16_t *p;
    memcpy(&p, &s->rss, sizeof p);
    return p;
}

int setup(void **state)
{
    (void)state;
    return lf_site_build(&g_site);
}

int teardown(void **state)
{
    (void)state;
    lf_site_free(&g_site);
    return 0;
}
