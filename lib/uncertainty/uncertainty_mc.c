/* The Monte Carlo method of the uncertainty (GUM Supplement 1): the
 * inputs common to all runs drawn from their distributions, draw i from its
 * own stream of (seed, i), the whole chain run once per draw on the
 * threaded loop (each draw writes only its own slot), the precision added as
 * a normal draw of its own stream. */
#include "uncertainty_private.h"
#include "parallel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the Monte Carlo method ---- */

/* The errors of draw i: every stated input common to all runs. */
static void draw_errors(const unc_eng *E, uint64_t seed, uint64_t i, double *e)
{
	pmm_mc_rng r;
	pmm_mc_rng_init(&r, seed, i);
	for (int s = 0; s < PMM_UNC_COUNT; s++) {
		const pmm_unc_input *in = &E->sp->in[s];
		e[s] = 0;
		if (!in->set || in->per_run || !(in->u > 0))
			continue;
		if (in->dist == PMM_UNC_RECTANGULAR)
			e[s] = in->u * sqrt(3.0) * (2 * pmm_mc_rng_uniform(&r) - 1);
		else
			e[s] = in->u * pmm_mc_rng_normal(&r);
	}
}

static int mc_one(const mc_ctx *M, unc_ws *w, size_t i, pmm_error *err)
{
	const unc_eng *E = M->E;
	double e[PMM_UNC_COUNT];
	draw_errors(E, M->o->seed, i, e);
	double *b = M->values + i * E->nall;
	int st = unc_eval(E, w, e, NULL, -1, b, err);
	unc_restore(E, w, -1);
	if (st != PMM_OK)
		return st;
	/* the precision: a normal draw of its own stream, added */
	for (size_t k = 0; k < E->ncond; k++) {
		if (!M->prec[k])
			continue;
		const unc_cond *C = &E->cinfo[k];
		double z[PMM_FIT_MAX_TERMS * 6];
		st = pmm_mc_source_draw(M->prec[k], M->o->seed ^ 0x9e3779b97f4a7c15ull, i, z);
		if (st != PMM_OK)
			return st;
		for (size_t q = 0; q < C->nkeep; q++) {
			double v;
			pmm_mc_source_coef(M->prec[k], q, NULL, NULL, &v, NULL);
			b[E->first[k] + C->keep[q]] += z[q] - v;
		}
	}
	return PMM_OK;
}

static int mc_task_fn(void *user, void *ws, size_t i)
{
	const mc_ctx *M = user;
	M->status[i] = mc_one(M, ws, i, NULL);
	if (M->status[i] != PMM_OK)
		for (size_t j = 0; j < M->E->nall; j++)
			M->values[i * M->E->nall + j] = NAN;
	return PMM_OK;
}

int unc_monte_carlo(const unc_eng *E, const pmm_unc_opts *o, mc_ctx *M, pmm_unc_result *R,
		       pmm_error *err)
{
	pmm_parallel_job job = {.n = o->ndraws, .chunk = 4, .nthreads = o->nthreads, .fn = mc_task_fn,
				.user = M, .ws_new = unc_job_ws_new, .ws_free = unc_job_ws_free,
				.progress = o->progress, .puser = o->user};
	int st = pmm_parallel_run(&job, NULL);
	if (st == PMM_EFAILED && o->progress)
		return pmm_error_set(err, PMM_EFAILED, NULL, 0, 0, "stopped by the caller");
	if (st != PMM_OK)
		return pmm_error_set(err, st, NULL, 0, 0, "the Monte Carlo draws could not run (%s)",
				     pmm_error_string(st));
	R->ndraws = o->ndraws;
	for (size_t i = 0; i < o->ndraws; i++) {
		if (M->status[i] == PMM_OK)
			continue;
		if (R->n_failed++ == 0) {
			unc_ws *w;
			pmm_error e1 = {0};
			pmm_error_clear(&e1);
			if (unc_ws_new(E, &w) == PMM_OK) {
				mc_one(M, w, i, &e1);
				unc_ws_free(w);
			}
			snprintf(R->first_failure, sizeof R->first_failure, "draw %zu: %.250s", i, e1.text);
		}
	}
	return PMM_OK;
}

