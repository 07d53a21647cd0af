/* The threaded loop (lib/parallel.h). Each thread keeps the first failure it
 * saw; the lowest item index over all threads wins, so the reported failure
 * does not depend on the schedule. */
#include "parallel.h"

#include <pmm/error.h>

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

int pmm_parallel_cores(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : n > PMM_MAX_THREADS ? PMM_MAX_THREADS : (int)n;
}

typedef struct loop {
	const pmm_parallel_job *job;
	atomic_size_t next, done;
	atomic_int stop;
	int code[PMM_MAX_THREADS];   /* first failure of each thread */
	size_t code_at[PMM_MAX_THREADS];
} loop;

typedef struct worker_arg {
	loop *lp;
	int id;
} worker_arg;

static void fail(loop *lp, int id, int code, size_t at)
{
	if (!lp->code[id] || at < lp->code_at[id]) {
		lp->code[id] = code;
		lp->code_at[id] = at;
	}
	atomic_store(&lp->stop, 1);
}

static void *worker(void *arg)
{
	worker_arg *w = arg;
	loop *lp = w->lp;
	const pmm_parallel_job *j = lp->job;
	void *ws = NULL;
	if (j->ws_new) {
		int st = j->ws_new(j->user, &ws);
		if (st) {
			fail(lp, w->id, st, j->n);
			return NULL;
		}
	}
	size_t chunk = j->chunk ? j->chunk : 1;
	while (!atomic_load(&lp->stop)) {
		size_t i0 = atomic_fetch_add(&lp->next, chunk);
		if (i0 >= j->n)
			break;
		size_t i1 = i0 + chunk < j->n ? i0 + chunk : j->n;
		for (size_t i = i0; i < i1; i++) {
			int st = j->fn(j->user, ws, i);
			if (st) {
				fail(lp, w->id, st, i);
				break;
			}
		}
		size_t done = atomic_fetch_add(&lp->done, i1 - i0) + (i1 - i0);
		/* the whole is told once, after the join */
		if (w->id == 0 && j->progress && done < j->n && j->progress(j->puser, done, j->n))
			fail(lp, w->id, PMM_EFAILED, j->n);
	}
	if (j->ws_free)
		j->ws_free(ws);
	return NULL;
}

int pmm_parallel_run(const pmm_parallel_job *job, size_t *failed_at)
{
	int nthreads = job->nthreads < 1 ? 1 : job->nthreads;
	if (failed_at)
		*failed_at = job->n;
	if (nthreads > PMM_MAX_THREADS)
		return PMM_ERANGE;
	if ((size_t)nthreads > job->n)
		nthreads = job->n ? (int)job->n : 1;
	loop *lp = calloc(1, sizeof *lp);
	worker_arg *w = calloc((size_t)nthreads, sizeof *w);
	pthread_t *tid = calloc((size_t)nthreads, sizeof *tid);
	if (!lp || !w || !tid) {
		free(lp);
		free(w);
		free(tid);
		return PMM_ENOMEM;
	}
	lp->job = job;
	atomic_init(&lp->next, 0);
	atomic_init(&lp->done, 0);
	atomic_init(&lp->stop, 0);
	/* a thread that cannot be made (a process limit) leaves its share to
	 * the others: worker 0, the calling thread, always runs */
	int started = 1, st = PMM_OK;
	for (int t = 1; t < nthreads; t++) {
		w[t] = (worker_arg){lp, t};
		if (pthread_create(&tid[t], NULL, worker, &w[t]) != 0)
			break;
		started++;
	}
	w[0] = (worker_arg){lp, 0};
	worker(&w[0]);
	for (int t = 1; t < started; t++)
		pthread_join(tid[t], NULL);
	/* the last chunk may have been another thread's: the caller hears of the
	 * whole once, from the calling thread, after the join */
	if (job->progress && job->n && !atomic_load(&lp->stop) && job->progress(job->puser, job->n, job->n))
		fail(lp, 0, PMM_EFAILED, job->n);
	size_t at = (size_t)-1;
	for (int t = 0; t < nthreads; t++)
		if (lp->code[t] && lp->code_at[t] <= at) {
			at = lp->code_at[t];
			st = lp->code[t];
		}
	if (failed_at && st != PMM_OK && at != (size_t)-1)
		*failed_at = at;
	free(lp);
	free(w);
	free(tid);
	return st;
}
