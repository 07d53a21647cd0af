/* The campaign fit's run results checked against their campaign, and the
 * static terms of a sequential fit rebuilt on its dynamic rows
 * (campaignfit.h): the sequential procedure subtracts the static stage's
 * contribution from the harmonic responses before the dynamic stage; when
 * the static coefficients change (a Monte Carlo bootstrap resample, a ridge
 * fit), the dynamic responses must change with them, and H, the static
 * terms' harmonic components over each run's measured cycle, is what this
 * file computes, the same way the design module builds its columns. Used by
 * the Monte Carlo sources (lib/mc_held.c, lib/mc_boot.c) and the shrinkage
 * (lib/shrink_campaign.c). */
#include <pmm/campaignfit.h>
#include <pmm/design.h>
#include <pmm/harmonics.h>
#include <pmm/mode.h>

#include <stdlib.h>
#include <string.h>

const pmm_run_result *pmm_campaign_fit_runs(const pmm_campaign *c, const pmm_campaign_fit *fit, pmm_error *err)
{
	if (!fit->run || fit->nrun != c->nrun) {
		pmm_error_set(err, PMM_EINVAL, c->path, 0, 0,
			      "the fit has %zu runs, the campaign %zu: it is not a fit of this campaign",
			      fit->nrun, c->nrun);
		return NULL;
	}
	for (size_t i = 0; i < c->nrun; i++)
		if (strcmp(fit->run[i].id, c->run[i].id)) {
			pmm_error_set(err, PMM_EINVAL, c->path, 0, 0,
				      "run %zu is '%s' in the fit and '%s' in the campaign: it is not a fit of "
				      "this campaign", i + 1, fit->run[i].id, c->run[i].id);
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

int pmm_campaign_fit_held_columns(const pmm_design *d, const pmm_run_result *res, const pmm_term *held,
				  size_t nterm, double *H)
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
