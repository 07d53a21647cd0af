/* The analysis of several runs at once (pmm_analysis_runs): one work item
 * per run on the threaded loop of lib/parallel.h. Each worker keeps the
 * error of the first run it saw fail; since a worker takes runs in
 * increasing order, that is its lowest, and the lowest over the workers is
 * the campaign's first failing run whatever the schedule. */
#include "parallel.h"

#include <pmm/analysis.h>

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

typedef struct worker_slot {
	pmm_error scratch;
	pmm_error first;     /* the error of this worker's first failing run */
	int first_code;
	size_t first_at;     /* its run index; (size_t)-1 when none failed */
} worker_slot;

typedef struct batch_ctx {
	const pmm_campaign *c;
	pmm_run_batch *b;
	worker_slot *slot;
	atomic_int nslot;
} batch_ctx;

static int slot_take(void *user, void **ws)
{
	batch_ctx *x = user;
	worker_slot *w = &x->slot[atomic_fetch_add(&x->nslot, 1)];
	w->first_at = (size_t)-1;
	*ws = w;
	return PMM_OK;
}

static int analyse_one(void *user, void *ws, size_t i)
{
	batch_ctx *x = user;
	pmm_run_batch *b = x->b;
	worker_slot *w = ws;
	if (b->want && !b->want[i])
		return PMM_OK;
	pmm_error *e = b->errs ? &b->errs[i] : &w->scratch;
	int st = pmm_analysis_run(x->c, &x->c->run[i], &b->res[i], e);
	if (b->status)
		b->status[i] = st;
	if (st == PMM_OK)
		return PMM_OK;
	if (w->first_at == (size_t)-1) {
		w->first = *e;
		w->first_code = st;
		w->first_at = i;
	}
	return b->keep_going ? PMM_OK : st;
}

int pmm_analysis_runs(const pmm_campaign *c, pmm_run_batch *b, pmm_error *err)
{
	if (!c || !b || !b->res)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	if (b->nthreads > PMM_MAX_THREADS)
		return pmm_error_set(err, PMM_ERANGE, NULL, 0, 0, "%d threads: at most %d", b->nthreads,
				     PMM_MAX_THREADS);
	if (b->status)
		for (size_t i = 0; i < c->nrun; i++)
			b->status[i] = PMM_RUN_NOT_ANALYSED;
	/* before any thread starts: GSL's global handler is set once */
	pmm_error_gsl_quiet();
	int nthreads = b->nthreads < 1 ? 1 : b->nthreads;
	batch_ctx x = {.c = c, .b = b, .slot = calloc((size_t)nthreads, sizeof *x.slot)};
	if (!x.slot)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	atomic_init(&x.nslot, 0);
	pmm_parallel_job job = {.n = c->nrun, .chunk = 1, .nthreads = nthreads, .fn = analyse_one,
				.user = &x, .ws_new = slot_take};
	int st = pmm_parallel_run(&job, NULL);
	const worker_slot *first = NULL;
	for (int t = 0; t < atomic_load(&x.nslot); t++)
		if (x.slot[t].first_at != (size_t)-1 && (!first || x.slot[t].first_at < first->first_at))
			first = &x.slot[t];
	if (first) {
		if (err)
			*err = first->first;
		st = first->first_code;
	} else if (st != PMM_OK) {
		st = pmm_error_set(err, st, NULL, 0, 0, "the analysis of the runs failed: %s", pmm_error_string(st));
	}
	free(x.slot);
	return st;
}
