/* The draws, on the threaded loop of lib/parallel.h: each thread has its
 * own workspace made once; draw i writes only slot i, so the result does
 * not depend on the number of threads or the schedule. The calling thread
 * reports progress between its chunks. */
#include "mc_private.h"
#include "parallel.h"

#include <math.h>
#include <stdlib.h>

/* ---- draws through an engine ---- */

typedef struct draw_ctx {
	const pmm_mc_source *src;
	const pmm_mc_opts *o;
	const mc_engine *e;
	double *values;
	int *status;
} draw_ctx;

typedef struct draw_ws {
	void *inner;
	double *coef;
	const draw_ctx *ctx;
} draw_ws;

static int draw_ws_new(void *user, void **ws)
{
	const draw_ctx *c = user;
	draw_ws *w = calloc(1, sizeof *w);
	if (!w)
		return PMM_ENOMEM;
	w->ctx = c;
	w->coef = malloc((c->src->ncoef + 1) * sizeof *w->coef);
	int st = w->coef ? PMM_OK : PMM_ENOMEM;
	if (!st && c->e->ws_new)
		st = c->e->ws_new(c->e->user, &w->inner);
	if (st) {
		free(w->coef);
		free(w);
		return st;
	}
	*ws = w;
	return PMM_OK;
}

static void draw_ws_free(void *p)
{
	draw_ws *w = p;
	if (!w)
		return;
	if (w->ctx->e->ws_free)
		w->ctx->e->ws_free(w->inner);
	free(w->coef);
	free(w);
}

static int draw_one(void *user, void *p, size_t i)
{
	const draw_ctx *c = user;
	draw_ws *w = p;
	double *out = c->values + i * c->e->nout;
	int st = pmm_mc_source_draw(c->src, c->o->seed, i, w->coef);
	if (st == PMM_ENOMEM)
		return st;
	if (st) {
		for (size_t k = 0; k < c->e->nout; k++)
			out[k] = NAN;
	} else {
		st = c->e->eval(c->e->user, w->inner, w->coef, out);
		if (st == PMM_ENOMEM)
			return st;
	}
	c->status[i] = st;
	return PMM_OK;
}

int mc_engine_run(const pmm_mc_source *src, const pmm_mc_opts *o, const mc_engine *e,
		  double *values, int *status)
{
	draw_ctx c = {src, o, e, values, status};
	pmm_parallel_job job = {.n = o->ndraws, .chunk = PMM_MC_CHUNK, .nthreads = o->nthreads,
				.fn = draw_one, .user = &c, .ws_new = draw_ws_new, .ws_free = draw_ws_free,
				.progress = o->progress, .puser = o->user};
	return pmm_parallel_run(&job, NULL);
}

/* ---- a caller's measure function ---- */

typedef struct fn_user {
	pmm_mc_fn fn;
	void *user;
} fn_user;

static int fn_eval(void *user, void *ws, const double *coef, double *out)
{
	const fn_user *f = user;
	return f->fn(f->user, coef, out);
}

int pmm_mc_run_fn(const pmm_mc_source *src, const pmm_mc_opts *o, pmm_mc_fn fn,
		  void *user, size_t nout, double *values, int *status)
{
	if (!src || !o || !fn || !values || nout == 0 || o->ndraws == 0)
		return PMM_EINVAL;
	int *st = status ? status : malloc(o->ndraws * sizeof *st);
	if (!st)
		return PMM_ENOMEM;
	fn_user f = {fn, user};
	mc_engine e = {.user = &f, .nout = nout, .eval = fn_eval};
	int rc = mc_engine_run(src, o, &e, values, st);
	if (!status)
		free(st);
	return rc;
}
