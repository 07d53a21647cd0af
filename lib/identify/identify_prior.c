/* The prior of an identification from a campaign fit: the chosen
 * coefficients' values and their full covariance, as the Monte Carlo draws
 * them (pmm_mc_source_covariance), cut down to the coefficients identified. */
#include <pmm/identify.h>
#include <pmm/mc.h>

#include <stdlib.h>

int pmm_identify_prior_from_fit(const pmm_campaign_fit *f, size_t fcond, const pmm_identify_opts *o,
				double *mean, double *cov, pmm_error *err)
{
	pmm_error_clear(err);
	if (!f || !o || !mean || !cov || fcond >= f->ncond || !o->nterm || o->nterm > PMM_IDENTIFY_MAX_TERMS)
		return PMM_EINVAL;
	pmm_mc_source *src = NULL;
	int st = pmm_mc_source_covariance(f, fcond, &src, err);
	if (st)
		return st;
	size_t n = pmm_mc_source_ncoef(src), idx[PMM_IDENTIFY_MAX_TERMS];
	for (size_t j = 0; !st && j < o->nterm; j++) {
		idx[j] = n;
		for (size_t k = 0; k < n && idx[j] == n; k++) {
			int eq;
			pmm_term t;
			double v, se;
			if (pmm_mc_source_coef(src, k, &eq, &t, &v, &se) == PMM_OK && eq == o->eq[j] &&
			    pmm_term_equal(&t, &o->term[j])) {
				idx[j] = k;
				mean[j] = v;
			}
		}
		if (idx[j] == n) {
			char name[PMM_TERM_TEXT_MAX];
			pmm_term_string(&o->term[j], name, sizeof name);
			st = pmm_error_set(err, PMM_ENOTFOUND, NULL, 0, 0,
					   "%c'%s is not among the campaign fit's chosen coefficients at h/T %g, Fn %g: "
					   "the fit gives no covariance for it (identify it without the campaign "
					   "prior, or fit it in the campaign)", "XYN"[o->eq[j]], name,
					   f->cond[fcond].h_T, f->cond[fcond].Fn);
		}
	}
	double *full = st ? NULL : malloc(n * n * sizeof *full);
	if (!st && !full)
		st = pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	if (!st && (st = pmm_mc_source_covariance_matrix(src, full)))
		pmm_error_set(err, st, NULL, 0, 0, "cannot take the campaign fit's covariance");
	for (size_t a = 0; !st && a < o->nterm; a++)
		for (size_t b = 0; b < o->nterm; b++)
			cov[a * o->nterm + b] = full[idx[a] * n + idx[b]];
	free(full);
	pmm_mc_source_free(src);
	return st;
}
