/* The bootstrap over runs. A condition's runs are grouped by test mode; a
 * draw resamples each group with replacement (same size), and every stage
 * of every equation is refitted by least squares on its chosen terms with
 * the rows of the resampled runs (a run drawn twice counts twice). Rows of
 * a run stay together, because the harmonic rows of one run share its
 * motion and its noise. In the sequential procedure the dynamic stage's
 * responses are corrected for the static stage's resampled coefficients,
 * y' = y + H (b_static - b_static*), so the static uncertainty propagates.
 * The term selection is not repeated: the draws are of the chosen model. */
#include "mc_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- building the source ---- */

static int add_to_group(pmm_mc_source *s, int mode, int run)
{
	size_t g = 0;
	while (g < s->ngroup && s->group[g].mode != mode)
		g++;
	if (g == s->ngroup) {
		s->group[g].mode = mode;
		s->group[g].run = malloc(s->maxrun * sizeof(int));
		if (!s->group[g].run)
			return PMM_ENOMEM;
		s->ngroup++;
	}
	mc_mode_group *G = &s->group[g];
	for (size_t i = 0; i < G->nrun; i++)
		if (G->run[i] == run)
			return PMM_OK;
	G->run[G->nrun++] = run;
	return PMM_OK;
}

/* Every run that any block uses, grouped by mode, in run order. */
static int make_groups(pmm_mc_source *s, const pmm_run_result *res, size_t nres)
{
	s->maxrun = nres;
	s->group = calloc(8, sizeof *s->group);
	if (!s->group)
		return PMM_ENOMEM;
	unsigned char *used = calloc(nres ? nres : 1, 1);
	if (!used)
		return PMM_ENOMEM;
	for (size_t b = 0; b < s->nblock; b++)
		for (size_t i = 0; i < s->block[b].n; i++)
			used[s->block[b].run[i]] = 1;
	int st = PMM_OK;
	for (size_t r = 0; !st && r < nres; r++)
		if (used[r])
			st = add_to_group(s, res[r].mode, (int)r);
	free(used);
	return st;
}

int pmm_mc_source_bootstrap(const pmm_campaign *c, const pmm_campaign_fit *fit,
			    size_t cond, pmm_mc_source **out, pmm_error *err)
{
	pmm_error_clear(err);
	if (!c || !out)
		return PMM_EINVAL;
	*out = NULL;
	pmm_error_gsl_quiet();
	pmm_mc_source *s;
	int st = mc_source_blocks(fit, cond, PMM_MC_BOOTSTRAP, &s);
	if (st)
		return st;
	const pmm_fit_condition *fc = &fit->cond[cond];
	const pmm_run_result *res = pmm_campaign_fit_runs(c, fit, err);
	st = res ? PMM_OK : PMM_EINVAL;
	size_t b = 0;
	for (int e = 0; !st && e < 3; e++)
		for (int g = 0; !st && g < fc->nstage[e]; g++, b++)
			st = mc_block_rows(&fc->stage[e][g], &s->block[b]);
	if (!st)
		st = make_groups(s, res, c->nrun);
	if (!st)
		st = mc_attach_held(fc, s, res);
	for (size_t g = 0; !st && g < s->ngroup; g++)
		if (s->group[g].nrun < 2) {
			size_t len = strlen(s->note);
			snprintf(s->note + len, sizeof s->note - len,
				 "%smode %c has a single run: it is in every resample as it is, so its scatter "
				 "is not in the draws", len ? "; " : "", s->group[g].mode);
		}
	if (st) {
		pmm_mc_source_free(s);
		return st;
	}
	*out = s;
	return PMM_OK;
}

/* ---- one draw ---- */

static int refit_block(const pmm_mc_source *s, const mc_block *B, const int *count,
		       double *coef)
{
	if (B->k == 0)
		return PMM_OK;
	size_t n = 0;
	for (size_t i = 0; i < B->n; i++)
		n += (size_t)count[B->run[i]];
	double *X = malloc((n * B->k + 1) * sizeof *X), *y = malloc((n + 1) * sizeof *y);
	if (!X || !y) {
		free(X);
		free(y);
		return PMM_ENOMEM;
	}
	const mc_block *S = B->held >= 0 ? &s->block[B->held] : NULL;
	size_t q = 0;
	for (size_t i = 0; i < B->n; i++) {
		double yi = B->y[i];
		for (size_t j = 0; S && j < S->k; j++)
			yi += B->H[i * S->k + j] * (S->value[j] - coef[S->first + j]);
		for (int c = 0; c < count[B->run[i]]; c++, q++) {
			memcpy(X + q * B->k, B->X + i * B->k, B->k * sizeof *X);
			y[q] = yi;
		}
	}
	int st = mc_ols(X, y, n, B->k, coef + B->first);
	free(X);
	free(y);
	return st;
}

int mc_bootstrap_refit(const pmm_mc_source *s, const int *count, double *coef)
{
	int st = PMM_OK;
	for (size_t b = 0; !st && b < s->nblock; b++)
		st = refit_block(s, &s->block[b], count, coef);
	return st;
}

int mc_bootstrap_draw(const pmm_mc_source *s, pmm_mc_rng *r, double *coef)
{
	int *count = calloc(s->maxrun ? s->maxrun : 1, sizeof *count);
	if (!count)
		return PMM_ENOMEM;
	for (size_t g = 0; g < s->ngroup; g++) {
		const mc_mode_group *G = &s->group[g];
		for (size_t j = 0; j < G->nrun; j++)
			count[G->run[pmm_mc_rng_below(r, G->nrun)]]++;
	}
	int st = mc_bootstrap_refit(s, count, coef);
	free(count);
	return st;
}
