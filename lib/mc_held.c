/* The static terms of a sequential fit rebuilt on its dynamic rows. The
 * sequential procedure subtracts the static stage's contribution from the
 * harmonic responses before the dynamic stage; when the static coefficients
 * change (a bootstrap resample, a ridge fit), the dynamic responses must
 * change with them, y_dyn' = y_dyn + H (b_static - b_static'), and H, the
 * static terms' harmonic components over each run's measured cycle, is what
 * this file computes, the same way the design module builds its columns. */
#include "mc_private.h"

#include <gsl/gsl_multifit.h>
#include <stdlib.h>
#include <string.h>

const pmm_run_result *mc_fit_runs(const pmm_campaign *c, const pmm_campaign_fit *fit, pmm_error *err)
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

/* ---- a block's rows, its held columns, and the static uncertainty's gain ---- */

int mc_block_rows(const pmm_fit_stage *st, mc_block *B)
{
	const pmm_design *d = st->design;
	size_t col[PMM_FIT_MAX_TERMS * 2], q = 0;
	for (size_t j = 0; j < d->p && q < B->k; j++)
		if (st->chosen[j] && pmm_term_equal(&d->term[j], &B->term[q]))
			col[q++] = j;
	B->n = d->n;
	B->X = malloc((d->n * B->k + 1) * sizeof *B->X);
	B->y = malloc((d->n + 1) * sizeof *B->y);
	B->run = malloc((d->n + 1) * sizeof *B->run);
	if (!B->X || !B->y || !B->run)
		return PMM_ENOMEM;
	for (size_t i = 0; i < d->n; i++) {
		for (size_t j = 0; j < B->k; j++)
			B->X[i * B->k + j] = d->X[i * d->p + col[j]];
		B->y[i] = d->y[i];
		B->run[i] = d->row[i].run;
	}
	return PMM_OK;
}

int mc_attach_held(const pmm_fit_condition *fc, pmm_mc_source *s, const pmm_run_result *res)
{
	size_t b = 0;
	for (int e = 0; e < 3; e++) {
		size_t first = b;
		for (int g = 0; g < fc->nstage[e]; g++, b++) {
			const pmm_fit_stage *st = &fc->stage[e][g];
			if (strcmp(st->name, "dynamic") || g == 0)
				continue;
			mc_block *B = &s->block[b], *S = &s->block[first];
			B->held = (int)first;
			B->H = malloc((B->n * S->k + 1) * sizeof *B->H);
			if (!B->H)
				return PMM_ENOMEM;
			int rc = mc_held_columns(st->design, res, S->term, S->k, B->H);
			if (rc)
				return rc;
		}
	}
	return PMM_OK;
}

int mc_ols(const double *X, const double *y, size_t n, size_t k, double *b)
{
	if (n <= k)
		return PMM_ESINGULAR;
	gsl_matrix_const_view A = gsl_matrix_const_view_array(X, n, k);
	gsl_vector_const_view Y = gsl_vector_const_view_array(y, n);
	gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, k);
	gsl_vector *c = gsl_vector_alloc(k);
	gsl_matrix *cov = gsl_matrix_alloc(k, k);
	int st = w && c && cov ? PMM_OK : PMM_ENOMEM;
	double chisq;
	size_t rank = 0;
	/* tolerance as the regression's rank rule, relative to the largest
	 * singular value of the column-balanced design */
	double tol = 20.0 * (double)(n + k) * 2.220446049250313e-16;
	if (!st && gsl_multifit_linear_tsvd(&A.matrix, &Y.vector, tol, c, cov, &chisq, &rank, w))
		st = PMM_EFAILED;
	if (!st && rank < k)
		st = PMM_ESINGULAR;
	for (size_t j = 0; !st && j < k; j++)
		b[j] = gsl_vector_get(c, j);
	gsl_multifit_linear_free(w);
	gsl_vector_free(c);
	gsl_matrix_free(cov);
	return st;
}

int mc_held_gain(mc_block *B, const mc_block *S)
{
	size_t kd = B->k, ks = S->k;
	B->G = malloc((kd * ks + 1) * sizeof *B->G);
	double *h = malloc((B->n + 1) * sizeof *h), *g = malloc((kd + 1) * sizeof *g);
	int st = B->G && h && g ? PMM_OK : PMM_ENOMEM;
	for (size_t j = 0; !st && j < ks; j++) {
		for (size_t i = 0; i < B->n; i++)
			h[i] = B->H[i * ks + j];
		st = mc_ols(B->X, h, B->n, kd, g);
		for (size_t i = 0; !st && i < kd; i++)
			B->G[i * ks + j] = g[i];
	}
	free(h);
	free(g);
	return st;
}
