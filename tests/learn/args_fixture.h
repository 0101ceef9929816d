/* The fixture of the learning API's argument tests (test_learn_args.c, test_learn_args_calib.c,
 * test_learn_args_n2n.c): the four-room site of learn_fixture.h, built once per group. */
#ifndef TRK_TEST_LEARN_ARGS_FIXTURE_H
#define TRK_TEST_LEARN_ARGS_FIXTURE_H

#include <stdint.h>

#include "learn_fixture.h"
#include "trk/site.h"

/* The group's site (built by setup, freed by teardown). */
extern lf_site_t g_site;

/* cmocka group setup and teardown of g_site. */
int setup(void **state);
int teardown(void **state);

/* The site's own map as a writable pointer: the functions must refuse to write in place. */
int16_t *map_alias(const trk_site_t *s);

#endif
