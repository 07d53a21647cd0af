/* The threaded loop behind every parallel stage: items [0, n) handed out in
 * chunks from an atomic counter to POSIX threads, the calling thread being
 * worker 0. Items are handed out in index order, so when the loop stops at
 * a failure every item below the lowest failing index has been run, as a
 * serial loop would have. Private to libpmm. */
#ifndef PMM_PARALLEL_PRIVATE_H
#define PMM_PARALLEL_PRIVATE_H

#include <pmm/parallel.h>

#include <stddef.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* Runs item i with the worker's own workspace; nonzero stops the loop. */
typedef int (*pmm_task_fn)(void *user, void *ws, size_t i);

typedef struct pmm_parallel_job {
	size_t n;            /* items */
	size_t chunk;        /* items per hand-out, >= 1 */
	int nthreads;        /* 1..PMM_MAX_THREADS; < 1 means 1 */
	pmm_task_fn fn;
	void *user;
	/* per-worker workspace, made once in the worker's thread; both may be NULL */
	int (*ws_new)(void *user, void **ws);
	void (*ws_free)(void *ws);
	/* called in the calling thread only (worker 0), between its chunks,
	 * with the items done so far; nonzero cancels the loop (PMM_EFAILED).
	 * A loop that ends whole always ends with one call with done == total
	 * (after the join, if another thread did the last chunk). May be NULL. */
	int (*progress)(void *puser, size_t done, size_t total);
	void *puser;
} pmm_parallel_job;

/* Runs the job. Returns PMM_OK, or the code of the lowest failing item
 * index (*failed_at gets that index when failed_at is not NULL; n when the
 * failure was not an item's), or PMM_ERANGE / PMM_ENOMEM / PMM_EFAILED.
 * Threads that cannot be created are done without: the calling thread runs
 * whatever the others do not. */
int pmm_parallel_run(const pmm_parallel_job *job, size_t *failed_at);

#pragma GCC visibility pop

#endif
