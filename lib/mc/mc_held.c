/* A Monte Carlo source's blocks of a sequential fit: each block's rows, the
 * static block its dynamic block holds (its terms on the dynamic rows from
 * the campaign fit's pmm_campaign_fit_held_columns) and the gain by which
 * the static coefficients' error moves the dynamic ones. */
#include "mc_private.h"

#include <gsl/gsl_multifit.h>
#include <stdlib.h>
#include <string.h>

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
			int rc = pmm_campaign_fit_held_columns(st->design, res, S->term, S->k, B->H);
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
