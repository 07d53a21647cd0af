/* Draw sources of the Monte Carlo: the coefficient blocks of one fitted
 * condition (one block per equation and stage, the chosen estimable terms),
 * and the two ways of drawing a coefficient vector: a multivariate normal
 * from each block's estimate and covariance s^2 (X'X)^-1 (lower Cholesky
 * factor, or the symmetric square root when rounding has left the matrix
 * semi-definite), or a bootstrap over runs (lib/mc_boot.c).
 *
 * In the sequential procedure the dynamic stage was fitted to responses from
 * which the static terms, held at their estimates, were subtracted:
 * b_D = (X'X)^-1 X' (y - H b_S). An error in b_S therefore moves b_D by
 * -G (b_S* - b_S), G = (X'X)^-1 X' H, and the covariance draw carries it:
 * b_S* = b_S + L_S z_S, then b_D* = b_D - G (b_S* - b_S) + L_D z_D (the
 * stages' data are different runs, so z_S and z_D are independent). The
 * joint covariance is then Cov(b_D) = S_D + G S_S G', Cov(b_D, b_S) = -G S_S. */
#include "mc_private.h"
#include "names.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void block_free(mc_block *b)
{
	free(b->term);
	free(b->value);
	free(b->se);
	free(b->chol);
	free(b->X);
	free(b->y);
	free(b->run);
	free(b->H);
	free(b->G);
}

static const char *const method_names[PMM_MC_METHOD_COUNT] = {
	[PMM_MC_COVARIANCE] = "covariance", [PMM_MC_BOOTSTRAP] = "bootstrap"};

PMM_NAME_PAIR(pmm_mc_method_parse, pmm_mc_method_name, method_names, PMM_MC_METHOD_COUNT)

void pmm_mc_source_free(pmm_mc_source *s)
{
	if (!s)
		return;
	for (size_t b = 0; b < s->nblock; b++)
		block_free(&s->block[b]);
	free(s->block);
	for (size_t g = 0; g < s->ngroup; g++)
		free(s->group[g].run);
	free(s->group);
	pmm_model_free(s->model);
	free(s->full);
	free(s);
}

int pmm_mc_source_method(const pmm_mc_source *s)
{
	return s->method;
}

size_t pmm_mc_source_ncoef(const pmm_mc_source *s)
{
	return s->ncoef;
}

int pmm_mc_source_coef(const pmm_mc_source *s, size_t k, int *eq, pmm_term *term,
		       double *value, double *se)
{
	if (!s || k >= s->ncoef)
		return PMM_EINVAL;
	size_t b = 0;
	while (k >= s->block[b].first + s->block[b].k)
		b++;
	const mc_block *B = &s->block[b];
	size_t j = k - B->first;
	if (eq)
		*eq = B->eq;
	if (term)
		*term = B->term[j];
	if (value)
		*value = B->value[j];
	if (se)
		*se = B->se[j];
	return PMM_OK;
}

const char *pmm_mc_source_note(const pmm_mc_source *s)
{
	return s->note;
}

const pmm_model *pmm_mc_source_model(const pmm_mc_source *s, size_t *cond)
{
	if (cond)
		*cond = 0;
	return s->model;
}

int pmm_mc_source_scale(pmm_mc_source *s, double factor)
{
	if (!s || s->method != PMM_MC_COVARIANCE || !(factor > 0.0) || !isfinite(factor))
		return PMM_EINVAL;
	s->scale = factor;
	return PMM_OK;
}

static const pmm_regress_result *stage_fit(const pmm_fit_stage *st)
{
	return st->final ? st->final : st->sel->step[st->sel->chosen].fit;
}

/* The estimable chosen columns of a stage: design column and fit index. */
static size_t stage_columns(const pmm_fit_stage *st, size_t *col, size_t *idx)
{
	const pmm_regress_result *fit = stage_fit(st);
	size_t k = 0;
	for (size_t j = 0, q = 0; j < st->design->p; j++) {
		if (!st->chosen[j])
			continue;
		if (!fit->coef[q].aliased) {
			col[k] = j;
			idx[k++] = q;
		}
		q++;
	}
	return k;
}

/* Lower factor L with L L' = A (k x k, overwritten by scratch): Cholesky,
 * or V sqrt(max(lambda, 0)) when A is only semi-definite. */
static int factor(double *A, size_t k, double *L)
{
	gsl_matrix_view a = gsl_matrix_view_array(A, k, k);
	gsl_matrix *c = gsl_matrix_alloc(k, k);
	if (!c)
		return PMM_ENOMEM;
	gsl_matrix_memcpy(c, &a.matrix);
	if (gsl_linalg_cholesky_decomp1(c) == GSL_SUCCESS) {
		for (size_t i = 0; i < k; i++)
			for (size_t j = 0; j < k; j++)
				L[i * k + j] = j <= i ? gsl_matrix_get(c, i, j) : 0.0;
		gsl_matrix_free(c);
		return PMM_OK;
	}
	gsl_matrix_free(c);
	gsl_vector *ev = gsl_vector_alloc(k);
	gsl_matrix *V = gsl_matrix_alloc(k, k);
	gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(k);
	int st = ev && V && w ? PMM_OK : PMM_ENOMEM;
	if (!st && gsl_eigen_symmv(&a.matrix, ev, V, w) != GSL_SUCCESS)
		st = PMM_EFAILED;
	for (size_t i = 0; !st && i < k; i++)
		for (size_t j = 0; j < k; j++)
			L[i * k + j] = gsl_matrix_get(V, i, j) * sqrt(fmax(gsl_vector_get(ev, j), 0.0));
	gsl_vector_free(ev);
	gsl_matrix_free(V);
	gsl_eigen_symmv_free(w);
	return st;
}

static int block_covariance(const pmm_fit_stage *st, mc_block *B, const size_t *idx,
			    pmm_error *err)
{
	const pmm_regress_result *fit = stage_fit(st);
	size_t k = B->k;
	if (!(fit->s > 0.0) || !isfinite(fit->s))
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "equation %c, %s stage: no residual scatter (saturated fit): no covariance",
				     "XYN"[B->eq], st->name);
	double *A = malloc(k * k * sizeof *A);
	B->chol = malloc(k * k * sizeof *B->chol);
	if (!A || !B->chol) {
		free(A);
		return PMM_ENOMEM;
	}
	double s2 = fit->s * fit->s;
	for (size_t i = 0; i < k; i++)
		for (size_t j = 0; j < k; j++)
			A[i * k + j] = s2 * fit->cov_unscaled[idx[i] * fit->ncol + idx[j]];
	int rc = factor(A, k, B->chol);
	free(A);
	return rc;
}

static int block_fill(const pmm_fit_stage *st, mc_block *B, size_t *col, size_t *idx)
{
	const pmm_regress_result *fit = stage_fit(st);
	B->eq = st->eq;
	B->held = -1;
	B->k = stage_columns(st, col, idx);
	size_t k = B->k ? B->k : 1;
	B->term = malloc(k * sizeof *B->term);
	B->value = malloc(k * sizeof *B->value);
	B->se = malloc(k * sizeof *B->se);
	if (!B->term || !B->value || !B->se)
		return PMM_ENOMEM;
	for (size_t j = 0; j < B->k; j++) {
		B->term[j] = st->design->term[col[j]];
		B->value[j] = fit->coef[idx[j]].value;
		B->se[j] = fit->coef[idx[j]].se;
	}
	return PMM_OK;
}

int mc_source_blocks(const pmm_campaign_fit *fit, size_t cond, int method,
		     pmm_mc_source **out)
{
	*out = NULL;
	if (!fit || cond >= fit->ncond)
		return PMM_EINVAL;
	const pmm_fit_condition *fc = &fit->cond[cond];
	pmm_mc_source *s = calloc(1, sizeof *s);
	if (!s)
		return PMM_ENOMEM;
	s->method = method;
	s->scale = 1.0;
	s->block = calloc(6, sizeof *s->block);
	int st = s->block ? pmm_model_copy_condition(fit->model, fc->model_index, &s->model)
			  : PMM_ENOMEM;
	size_t col[PMM_FIT_MAX_TERMS * 2], idx[PMM_FIT_MAX_TERMS * 2];
	for (int e = 0; !st && e < 3; e++)
		for (int g = 0; !st && g < fc->nstage[e]; g++) {
			mc_block *B = &s->block[s->nblock++];
			st = block_fill(&fc->stage[e][g], B, col, idx);
			B->first = s->ncoef;
			s->ncoef += B->k;
		}
	if (st) {
		pmm_mc_source_free(s);
		return st;
	}
	*out = s;
	return PMM_OK;
}

/* The gain G of every sequential dynamic block on its static block (the
 * rows and held columns are only needed to make it, and are released). */
static int attach_gains(const pmm_campaign_fit *fit, const pmm_fit_condition *fc, pmm_mc_source *s,
			pmm_error *err)
{
	int sequential = 0;
	for (int e = 0; e < 3; e++)
		sequential |= fc->nstage[e] > 1;
	if (!sequential)
		return PMM_OK;
	if (!fit->run)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "the fit holds no run analysis: the static stage's uncertainty cannot "
				     "be carried into the dynamic stage");
	size_t b = 0;
	for (int e = 0; e < 3; e++)
		for (int g = 0; g < fc->nstage[e]; g++, b++)
			if (g > 0) {
				int st = mc_block_rows(&fc->stage[e][g], &s->block[b]);
				if (st)
					return st;
			}
	int st = mc_attach_held(fc, s, fit->run);
	for (size_t k = 0; !st && k < s->nblock; k++) {
		mc_block *B = &s->block[k];
		if (B->held >= 0 && B->k > 0 && s->block[B->held].k > 0) {
			st = mc_held_gain(B, &s->block[B->held]);
			if (st == PMM_ESINGULAR)
				st = pmm_error_set(err, PMM_ESINGULAR, NULL, 0, 0,
						   "condition h/T %g Fn %.4f, equation %c: the dynamic stage's "
						   "chosen terms are collinear on its rows: no gain for the static "
						   "stage's uncertainty", fc->h_T, fc->Fn, "XYN"[B->eq]);
		}
		free(B->X);
		free(B->y);
		free(B->run);
		free(B->H);
		B->X = B->y = B->H = NULL;
		B->run = NULL;
		B->n = 0;
		if (!B->G)
			B->held = -1;
	}
	return st;
}

int pmm_mc_source_covariance(const pmm_campaign_fit *fit, size_t cond,
			     pmm_mc_source **out, pmm_error *err)
{
	pmm_error_clear(err);
	if (!out)
		return PMM_EINVAL;
	pmm_error_gsl_quiet();
	pmm_mc_source *s;
	int st = mc_source_blocks(fit, cond, PMM_MC_COVARIANCE, &s);
	if (st)
		return st;
	const pmm_fit_condition *fc = &fit->cond[cond];
	size_t col[PMM_FIT_MAX_TERMS * 2], idx[PMM_FIT_MAX_TERMS * 2], b = 0;
	for (int e = 0; !st && e < 3; e++)
		for (int g = 0; !st && g < fc->nstage[e]; g++, b++) {
			stage_columns(&fc->stage[e][g], col, idx);
			if (s->block[b].k)
				st = block_covariance(&fc->stage[e][g], &s->block[b], idx, err);
		}
	if (!st)
		st = attach_gains(fit, fc, s, err);
	if (st) {
		pmm_mc_source_free(s);
		return st;
	}
	*out = s;
	return PMM_OK;
}

int pmm_mc_source_covariance_matrix(const pmm_mc_source *s, double *cov)
{
	if (!s || !cov || s->method != PMM_MC_COVARIANCE)
		return PMM_EINVAL;
	size_t n = s->ncoef;
	memset(cov, 0, n * n * sizeof *cov);
	if (s->full) {
		for (size_t i = 0; i < n; i++)
			for (size_t j = 0; j < n; j++) {
				double v = 0;
				for (size_t q = 0; q < n; q++)
					v += s->full[i * n + q] * s->full[j * n + q];
				cov[i * n + j] = s->scale * v;
			}
		return PMM_OK;
	}
	/* each block's own S = scale L L' */
	for (size_t b = 0; b < s->nblock; b++) {
		const mc_block *B = &s->block[b];
		for (size_t i = 0; i < B->k; i++)
			for (size_t j = 0; j < B->k; j++) {
				double v = 0;
				for (size_t q = 0; q < B->k; q++)
					v += B->chol[i * B->k + q] * B->chol[j * B->k + q];
				cov[(B->first + i) * n + B->first + j] = s->scale * v;
			}
	}
	/* a dynamic block D holding S: Cov(D, S) = -G S_S, Cov(D) += G S_S G'
	 * (S is a static block, itself holding nothing, so S_S is final) */
	for (size_t b = 0; b < s->nblock; b++) {
		const mc_block *D = &s->block[b];
		if (D->held < 0 || !D->G)
			continue;
		const mc_block *S = &s->block[D->held];
		size_t kd = D->k, ks = S->k;
		double *GS = malloc((kd * ks + 1) * sizeof *GS);
		if (!GS)
			return PMM_ENOMEM;
		for (size_t i = 0; i < kd; i++)
			for (size_t j = 0; j < ks; j++) {
				double v = 0;
				for (size_t q = 0; q < ks; q++)
					v += D->G[i * ks + q] * cov[(S->first + q) * n + S->first + j];
				GS[i * ks + j] = v;
				cov[(D->first + i) * n + S->first + j] = -v;
				cov[(S->first + j) * n + D->first + i] = -v;
			}
		for (size_t i = 0; i < kd; i++)
			for (size_t j = 0; j < kd; j++) {
				double v = 0;
				for (size_t q = 0; q < ks; q++)
					v += GS[i * ks + q] * D->G[j * ks + q];
				cov[(D->first + i) * n + D->first + j] += v;
			}
		free(GS);
	}
	return PMM_OK;
}

int pmm_mc_source_set_covariance(pmm_mc_source *s, const double *cov)
{
	if (!s || !cov || s->method != PMM_MC_COVARIANCE || s->ncoef == 0)
		return PMM_EINVAL;
	size_t n = s->ncoef;
	double *A = malloc(n * n * sizeof *A), *L = malloc(n * n * sizeof *L);
	if (!A || !L) {
		free(A);
		free(L);
		return PMM_ENOMEM;
	}
	memcpy(A, cov, n * n * sizeof *A);
	int st = factor(A, n, L);
	free(A);
	if (st != PMM_OK) {
		free(L);
		return st;
	}
	free(s->full);
	s->full = L;
	return PMM_OK;
}

/* A draw from the covariance laid in: value + sqrt(scale) L z. */
static void draw_full(const pmm_mc_source *s, pmm_mc_rng *r, double *coef)
{
	const size_t n = s->ncoef;
	double z[PMM_FIT_MAX_TERMS * 6];
	for (size_t j = 0; j < n; j++)
		z[j] = pmm_mc_rng_normal(r);
	const double f = sqrt(s->scale);
	for (size_t b = 0; b < s->nblock; b++) {
		const mc_block *B = &s->block[b];
		for (size_t i = 0; i < B->k; i++) {
			const double *row = s->full + (B->first + i) * n;
			double v = 0;
			for (size_t j = 0; j < n; j++)
				v += row[j] * z[j];
			coef[B->first + i] = B->value[i] + f * v;
		}
	}
}

static void draw_normal(const pmm_mc_source *s, pmm_mc_rng *r, double *coef)
{
	if (s->full) {
		draw_full(s, r, coef);
		return;
	}
	double z[PMM_FIT_MAX_TERMS * 2];
	double f = sqrt(s->scale);
	for (size_t b = 0; b < s->nblock; b++) {
		const mc_block *B = &s->block[b];
		for (size_t j = 0; j < B->k; j++)
			z[j] = pmm_mc_rng_normal(r);
		for (size_t i = 0; i < B->k; i++) {
			double v = 0;
			for (size_t j = 0; j <= i; j++)
				v += B->chol[i * B->k + j] * z[j];
			/* the semi-definite square root is full, not triangular */
			for (size_t j = i + 1; j < B->k; j++)
				v += B->chol[i * B->k + j] * z[j];
			coef[B->first + i] = B->value[i] + f * v;
		}
		/* a dynamic block moves with the static one it holds (drawn before it) */
		if (B->held >= 0 && B->G) {
			const mc_block *S = &s->block[B->held];
			for (size_t i = 0; i < B->k; i++) {
				double v = 0;
				for (size_t j = 0; j < S->k; j++)
					v += B->G[i * S->k + j] * (coef[S->first + j] - S->value[j]);
				coef[B->first + i] -= v;
			}
		}
	}
}

int pmm_mc_source_draw(const pmm_mc_source *s, uint64_t seed, uint64_t i, double *coef)
{
	if (!s || !coef)
		return PMM_EINVAL;
	pmm_mc_rng r;
	pmm_mc_rng_init(&r, seed, i);
	if (s->method == PMM_MC_COVARIANCE) {
		draw_normal(s, &r, coef);
		return PMM_OK;
	}
	return mc_bootstrap_draw(s, &r, coef);
}
