/* The model side of a Monte Carlo draw: a private copy of one fitted
 * condition (pmm_model_copy_condition), made once per thread, and the
 * writing of a drawn coefficient vector into it. The simulator compiles
 * the copy afresh for every draw; nothing else is allocated per draw. */
#include "mc_private.h"

#include <math.h>
#include <stdlib.h>

int mc_model_set(pmm_model *m, size_t cond, const pmm_mc_source *s,
		 const double *coef)
{
	for (size_t b = 0; b < s->nblock; b++) {
		const mc_block *B = &s->block[b];
		for (size_t j = 0; j < B->k; j++) {
			if (!isfinite(coef[B->first + j]))
				return PMM_EDATA;
			pmm_coef c = {.term = B->term[j], .value = coef[B->first + j], .se = NAN,
				      .t = NAN, .source = PMM_SOURCE_FITTED};
			int st = pmm_model_set_coef(m, cond, B->eq, &c);
			if (st)
				return st;
		}
	}
	return PMM_OK;
}
