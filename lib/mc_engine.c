/* The threaded draw loop. Draws are handed out in chunks from an atomic
 * counter to POSIX threads (the calling thread is worker 0), each thread
 * with its own workspace made once; draw i writes only slot i, so the
 * result does not depend on the number of threads or the schedule. The
 * calling thread reports progress between its chunks. */
#include "mc_private.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>

typedef struct par_ctx {
	size_t n;
	mc_task_fn fn;
	void *user;
	int (*ws_new)(void *user, void **ws);
	void (*ws_free)(void *ws);
	atomic_size_t next, done;
	atomic_int stop;
	int code[PMM_MC_MAX_THREADS];      /* first failure of each thread */
	size_t code_at[PMM_MC_MAX_THREADS];
} par_ctx;

typedef struct par_worker {
	par_ctx *ctx;
	int id;
	pmm_mc_progress_fn progress;
	void *puser;
} par_worker;

static void fail(par_ctx *c, int id, int code, size_t at)
{
	if (!c->code[id] || at < c->code_at[id]) {
		c->code[id] = code;
		c->code_at[id] = at;
	}
	atomic_store(&c->stop, 1);
}

static void *worker(void *arg)
{
	par_worker *w = arg;
	par_ctx *c = w->ctx;
	void *ws = NULL;
	if (c->ws_new) {
		int st = c->ws_new(c->user, &ws);
		if (st) {
			fail(c, w->id, st, 0);
			return NULL;
		}
	}
	while (!atomic_load(&c->stop)) {
		size_t i0 = atomic_fetch_add(&c->next, PMM_MC_CHUNK);
		if (i0 >= c->n)
			break;
		size_t i1 = i0 + PMM_MC_CHUNK < c->n ? i0 + PMM_MC_CHUNK : c->n;
		for (size_t i = i0; i < i1; i++) {
			int st = c->fn(c->user, ws, i);
			if (st) {
				fail(c, w->id, st, i);
				break;
			}
		}
		size_t done = atomic_fetch_add(&c->done, i1 - i0) + (i1 - i0);
		if (w->progress && w->progress(w->puser, done, c->n))
			fail(c, w->id, PMM_EFAILED, c->n);
	}
	if (c->ws_free)
		c->ws_free(ws);
	return NULL;
}

int mc_parallel(size_t n, int nthreads, mc_task_fn fn, void *user,
		int (*ws_new)(void *user, void **ws), void (*ws_free)(void *ws),
		pmm_mc_progress_fn progress, void *puser)
{
	if (nthreads < 1)
		nthreads = 1;
	if (nthreads > PMM_MC_MAX_THREADS)
		return PMM_ERANGE;
	par_ctx *c = calloc(1, sizeof *c);
	par_worker *w = calloc((size_t)nthreads, sizeof *w);
	pthread_t *tid = calloc((size_t)nthreads, sizeof *tid);
	if (!c || !w || !tid) {
		free(c);
		free(w);
		free(tid);
		return PMM_ENOMEM;
	}
	*c = (par_ctx){.n = n, .fn = fn, .user = user, .ws_new = ws_new, .ws_free = ws_free};
	atomic_init(&c->next, 0);
	atomic_init(&c->done, 0);
	atomic_init(&c->stop, 0);
	int started = 1, st = PMM_OK;
	for (int t = 1; t < nthreads; t++) {
		w[t] = (par_worker){c, t, NULL, NULL};
		if (pthread_create(&tid[t], NULL, worker, &w[t]) != 0) {
			st = PMM_EFAILED;
			atomic_store(&c->stop, 1);
			break;
		}
		started++;
	}
	w[0] = (par_worker){c, 0, progress, puser};
	worker(&w[0]);
	for (int t = 1; t < started; t++)
		pthread_join(tid[t], NULL);
	/* the failure of the lowest draw index wins, whichever thread saw it */
	size_t at = (size_t)-1;
	for (int t = 0; t < nthreads; t++)
		if (c->code[t] && c->code_at[t] <= at) {
			at = c->code_at[t];
			st = c->code[t];
		}
	free(c);
	free(w);
	free(tid);
	return st;
}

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
	return mc_parallel(o->ndraws, o->nthreads, draw_one, &c, draw_ws_new, draw_ws_free,
			   o->progress, o->user);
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
