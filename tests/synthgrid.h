/* Helpers of the tests that build pmm synth plans in code: a plan's grids
 * (the scratch files they write are tmpdir.h's). Static inline functions,
 * like check.h and tmpdir.h. */
#ifndef PMM_TEST_SYNTHGRID_H
#define PMM_TEST_SYNTHGRID_H

#include "tmpdir.h"

#include <pmm/synth.h>

#include <stdio.h>
#include <string.h>

/* A new grid of mode in plan p, every list empty (the defaults). */
static inline pmm_synth_grid *test_add_grid(pmm_synth_plan *p, int mode)
{
	pmm_synth_grid *g = &p->grid[p->ngrid++];
	memset(g, 0, sizeof *g);
	g->mode = mode;
	snprintf(g->name, sizeof g->name, "mode %c", mode);
	return g;
}

static inline void test_set_list(pmm_synth_list *l, const double *v, size_t n)
{
	l->n = n;
	for (size_t i = 0; i < n; i++)
		l->v[i] = v[i];
}

#endif
