/* The static terms of a sequential fit rebuilt on its dynamic rows. The
 * sequential procedure subtracts the static stage's contribution from the
 * harmonic responses before the dynamic stage; when the static coefficients
 * change (a bootstrap resample, a ridge fit), the dynamic responses must
 * change with them, y_dyn' = y_dyn + H (b_static - b_static'), and H, the
 * static terms' harmonic components over each run's measured cycle, is what
 * this file computes, the same way the design module builds its columns. */
#include "mc_private.h"

#include <stdlib.h>

const pmm_run_result *mc_fit_runs(const pmm_campaign *c, const pmm_campaign_fit *fit, pmm_error *err)
{
	if (!fit->run || fit->nrun != c->nrun) {
		pmm_error_set(err, PMM_EINVAL, c->path, 0, 0,
			      "the fit has %zu runs, the campaign %zu: it is not a fit of this campaign",
			      fit->nrun, c->nrun);
		return NULL;
	}
	return fit->run;
}

/* The components of every held term over the cycle of run r, up to
 * harmonic K: mean[j], a[j][k], b[j][k]. */
typedef struct term_comp {
	double mean, a[PMM_HARMONICS_MAX + 1], b[PMM_HARMONICS_MAX + 1];
} term_comp;

static void run_components(const pmm_run_result *r, const pmm_term *held, size_t nterm, int K,
			   term_comp *tc)
{
	for (size_t j = 0; j < nterm; j++) {
		if (!pmm_mode_is_dynamic(r->mode)) {
			pmm_state s;
			pmm_design_state(r, 0.0, &s);
			tc[j].mean = pmm_term_value(&held[j], &s);
			continue;
		}
		pmm_design_term_harmonics(r, &held[j], K, &tc[j].mean, tc[j].a, tc[j].b);
	}
}

static int row_value(const pmm_row_info *ri, const term_comp *tc, double *v)
{
	switch (ri->kind) {
	case 'm': *v = tc->mean; return PMM_OK;
	case 'c': *v = tc->a[ri->harmonic]; return PMM_OK;
	case 's': *v = tc->b[ri->harmonic]; return PMM_OK;
	default: return PMM_EDATA;
	}
}

int mc_held_columns(const pmm_design *d, const pmm_run_result *res,
		    const pmm_term *held, size_t nterm, double *H)
{
	term_comp *tc = calloc(nterm ? nterm : 1, sizeof *tc);
	if (!tc)
		return PMM_ENOMEM;
	int st = PMM_OK;
	for (size_t i = 0; !st && i < d->n;) {
		/* the rows of one run are contiguous: its components once */
		size_t e = i;
		int K = 0;
		while (e < d->n && d->row[e].run == d->row[i].run) {
			if (d->row[e].kind != 'm' && d->row[e].harmonic > K)
				K = d->row[e].harmonic;
			e++;
		}
		if (K > PMM_HARMONICS_MAX) {
			st = PMM_EDATA;
			break;
		}
		run_components(&res[d->row[i].run], held, nterm, K, tc);
		for (; !st && i < e; i++)
			for (size_t j = 0; !st && j < nterm; j++)
				st = row_value(&d->row[i], &tc[j], &H[i * nterm + j]);
	}
	free(tc);
	return st;
}
