/* Helpers of the tests that build pmm synth plans in code and write scratch
 * files: a path in the test's scratch folder, a text file, and a plan's
 * grids. Static inline functions, like check.h and tmpdir.h. */
#ifndef PMM_TEST_SYNTHGRID_H
#define PMM_TEST_SYNTHGRID_H

#include <pmm/synth.h>

#include <stdio.h>
#include <string.h>

/* dir/name in one of four rotating buffers (so that a call may take two). */
static inline const char *test_path(const char *dir, const char *name)
{
	static char buf[4][512];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
	return buf[k];
}

/* Writes text to path; 0, or -1 when it cannot be opened. */
static inline int test_write_text(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return -1;
	fputs(text, f);
	fclose(f);
	return 0;
}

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
