/* libFuzzer harness of the trials file reader (lib/trials.c): the input is a
 * trials file. Rows read without error must hold terminated strings, a side
 * of +-1 and finite conditions. */
#include "fuzz_common.h"

#include <pmm/trials.h>

#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file(0, "trials.csv", data, size);
	pmm_trials *t = NULL;
	pmm_error err = {0};
	int st = pmm_trials_read(path, &t, &err);
	if (!fuzz_read_ok(st, &err, t))
		return 0;
	FUZZ_ASSERT(t->n > 0, "no rows");
	for (size_t i = 0; i < t->n; i++) {
		const pmm_trial *r = &t->row[i];
		FUZZ_ASSERT(r->side == 1 || r->side == -1, "side %d", r->side);
		FUZZ_ASSERT(isfinite(r->h_T) && isfinite(r->speed_kn) && isfinite(r->rudder),
			    "row %zu: a condition is not finite", i);
		FUZZ_ASSERT(!isinf(r->psi) && !isinf(r->trial) && !isinf(r->paper),
			    "row %zu: an infinite value", i);
		FUZZ_ASSERT(memchr(r->measure, '\0', sizeof r->measure) &&
				    memchr(r->unit, '\0', sizeof r->unit) &&
				    memchr(r->source, '\0', sizeof r->source) &&
				    memchr(r->note, '\0', sizeof r->note),
			    "row %zu: a string is not terminated", i);
	}
	pmm_trials_free(t);
	return 0;
}
