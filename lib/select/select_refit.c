/* Refitting the models of a search from an updated factorisation. The
 * searches visit models that differ from the last by one term (backward,
 * forward, stepwise) or, for the kept models of all subsets, by a few. A
 * from-scratch fit of each would gather its columns, factor all n rows
 * again and compute every statistic; here the QR of the current model is
 * carried along on the compressed (p+1) x (p+1) triangle of the design
 * (regress_update.c: Givens insertion and deletion), and the dense
 * engine's fast path takes the model's triangle from it
 * (pmm_regress_dense_from_r_), so that only the residuals and leverages
 * pass over the rows. The statistics are those of the from-scratch fit to
 * rounding; where the conditioning asks for refinement (near-collinear
 * columns, exact fits: the rule of docs/statistics.md), the model is
 * refitted from scratch as before. */
#include "select_private.h"

#include "regress_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void pmm_select_refit_free_(pmm_select_ctx_ *c)
{
	pmm_qrup_free_(c->up);
	free(c->css);
	free(c->uss);
	free(c->tri);
	free(c->r0);
	free(c->scale);
	c->up = NULL;
	c->css = c->uss = c->tri = c->r0 = c->scale = NULL;
}

/* R of [X D^-1, y] by the row blocks (D: the column norms, 1 for a zero
 * column), for the searches that have no RSS workspace. */
static int own_triangle(pmm_select_ctx_ *c)
{
	size_t p = c->p, m = p + 1;
	c->r0 = malloc(m * m * sizeof *c->r0);
	c->scale = malloc(p * sizeof *c->scale);
	double *inv = malloc(p * sizeof *inv);
	pmm_tsqr_ *t = pmm_tsqr_alloc_(m);
	int status = PMM_ENOMEM;
	if (c->r0 && c->scale && inv && t) {
		for (size_t j = 0; j < p; j++) {
			c->scale[j] = c->uss[j] > 0.0 ? sqrt(c->uss[j]) : 1.0;
			inv[j] = 1.0 / c->scale[j];
		}
		pmm_tsqr_dense_(t, c->d->X, c->d->y, c->n, inv);
		memcpy(c->r0, pmm_tsqr_finish_(t), m * m * sizeof *c->r0);
		status = PMM_OK;
	}
	free(inv);
	pmm_tsqr_free_(t);
	return status;
}

/* The factorisation and the columns' sums of squares, on first use: on
 * the RSS workspace's R when the search has one (forward, stepwise), else
 * on R from the row blocks. PMM_EDATA for a design with values that are
 * not finite (or square to more than DBL_MAX): refitted from scratch. */
static int refit_setup(pmm_select_ctx_ *c)
{
	const pmm_design *d = c->d;
	size_t n = c->n, p = c->p;
	c->css = malloc(p * sizeof *c->css);
	c->uss = malloc(p * sizeof *c->uss);
	c->tri = malloc((p + 1) * (p + 1) * sizeof *c->tri);
	if (!c->css || !c->uss || !c->tri)
		return PMM_ENOMEM;
	for (size_t j = 0; j < p; j++) {
		c->css[j] = pmm_regress_css_(d->X + j, n, p);
		c->uss[j] = pmm_regress_uss_(d->X + j, n, p);
		if (!isfinite(c->uss[j]))
			return PMM_EDATA; /* the fit from scratch names the value */
	}
	if (!isfinite(pmm_regress_uss_(d->y, n, 1)))
		return PMM_EDATA;
	if (c->ws)
		return pmm_qrup_alloc_(pmm_regress_ws_triangle_(c->ws), p,
				       pmm_regress_ws_scale_(c->ws)[p], &c->up);
	int status = own_triangle(c);
	return status == PMM_OK ? pmm_qrup_alloc_(c->r0, p, 1.0, &c->up) : status;
}

int pmm_select_refit_(pmm_select_ctx_ *c, const unsigned char *in,
		      const pmm_regress_input *ri, pmm_regress_result **fit, int *refine)
{
	*fit = NULL;
	*refine = 0;
	if (c->refit == PMM_REFIT_AUTO_) /* what a fit from scratch would cost */
		c->refit = (double)c->n * (double)(c->p + 1) * (double)(c->p + 1) >=
					   PMM_SELECT_UPDATE_WORK_
				   ? PMM_REFIT_UPDATED_
				   : PMM_REFIT_SCRATCH_;
	if (c->refit == PMM_REFIT_SCRATCH_)
		return PMM_OK;
	if (!c->up) {
		int status = refit_setup(c);
		if (status == PMM_ENOMEM)
			return status;
		if (status != PMM_OK) { /* the fit from scratch says why */
			pmm_select_refit_free_(c);
			c->refit = PMM_REFIT_SCRATCH_;
			return PMM_OK;
		}
	}
	int status = pmm_qrup_move_to_(c->up, in);
	if (status != PMM_OK)
		return status;
	pmm_qrup_triangle_(c->up, c->tri);
	status = pmm_regress_dense_from_r_(ri, c->d->X, c->p, pmm_qrup_cols_(c->up), c->tri,
					   c->ws ? pmm_regress_ws_scale_(c->ws) : c->scale,
					   ri->has_intercept ? c->css : c->uss, fit, c->err);
	*refine = status == PMM_OK && !*fit;
	return status;
}

int pmm_select_refit_rss_(pmm_select_ctx_ *c, const unsigned char *in, long j, double *rss)
{
	if (c->refit != PMM_REFIT_UPDATED_ || !c->up ||
	    memcmp(pmm_qrup_in_(c->up), in, c->p) != 0)
		return 0;
	if (j < 0)
		*rss = pmm_qrup_rss_(c->up);
	else if (in[j])
		*rss = pmm_qrup_rss_dropped_(c->up, (size_t)j, c->tri);
	else
		*rss = pmm_qrup_rss_added_(c->up, (size_t)j, pmm_regress_default_tol_(c->n, c->p));
	return 1;
}
