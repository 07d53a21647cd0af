/* libFuzzer harness of the synth test-plan reader (lib/synth_plan.c): the
 * input is a plan file. A plan read without error must pass the library's
 * own pmm_synth_plan_check and have finite timing and ship values. */
#include "fuzz_common.h"

#include <pmm/synth.h>

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file(0, "plan.ini", data, size);
	pmm_synth_plan *p = NULL;
	pmm_error err;
	int st = pmm_synth_plan_read(path, &p, &err);
	if (st != PMM_OK) {
		fuzz_check_error(st, &err);
		FUZZ_ASSERT(p == NULL, "output set on failure");
		return 0;
	}
	st = pmm_synth_plan_check(p, &err);
	FUZZ_ASSERT(st == PMM_OK, "a plan read without error fails its check: %s", err.text);
	FUZZ_ASSERT(isfinite(p->rate) && p->rate > 0 && isfinite(p->static_duration) &&
			    isfinite(p->periods) && isfinite(p->transient_periods) &&
			    isfinite(p->tail_periods) && isfinite(p->ship.lpp),
		    "timing or ship not finite");
	pmm_synth_plan_free(p);
	return 0;
}
