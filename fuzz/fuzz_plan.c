/* libFuzzer harness of the synth test-plan reader (lib/synth_plan.c): the
 * input is a plan file. A plan read without error must pass the library's
 * own pmm_synth_plan_check and have finite timing, ship and grid values. */
#include "fuzz_common.h"

#include <pmm/synth.h>

#include <math.h>

static void check_list(const pmm_synth_list *l, const char *what, size_t grid)
{
	FUZZ_ASSERT(l->n <= PMM_SYNTH_LIST_MAX, "%s of grid %zu: %zu values", what, grid, (size_t)l->n);
	for (size_t i = 0; i < (size_t)l->n; i++)
		FUZZ_ASSERT(isfinite(l->v[i]), "%s of grid %zu: value %zu is %g", what, grid, i, l->v[i]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file(0, "plan.ini", data, size);
	pmm_synth_plan *p = NULL;
	pmm_error err = {0};
	int st = pmm_synth_plan_read(path, &p, &err);
	if (!fuzz_read_ok(st, &err, p))
		return 0;
	st = pmm_synth_plan_check(p, &err);
	FUZZ_ASSERT(st == PMM_OK, "a plan read without error fails its check: %s", err.text);
	FUZZ_ASSERT(isfinite(p->rate) && p->rate > 0 && isfinite(p->static_duration) &&
			    isfinite(p->periods) && isfinite(p->transient_periods) &&
			    isfinite(p->tail_periods) && isfinite(p->ship.lpp),
		    "timing or ship not finite");
	check_list(&p->depths, "depths", 0);
	for (size_t g = 0; g < p->ngrid; g++) {
		const pmm_synth_grid *gr = &p->grid[g];
		const pmm_synth_list *l[] = {&gr->speed, &gr->frequency, &gr->eta, &gr->rudder, &gr->drift,
					     &gr->sway, &gr->yaw, &gr->surge, &gr->phase};
		for (size_t k = 0; k < sizeof l / sizeof l[0]; k++)
			check_list(l[k], "a list", g);
	}
	pmm_synth_plan_free(p);
	return 0;
}
