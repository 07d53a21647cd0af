/* The threaded loop (lib/base/parallel.h): every item runs once whatever the
 * number of threads, the lowest failing item is the one reported, and the
 * caller's progress hears of the whole loop once, with done == total, from
 * the calling thread, even when another thread did the last chunk (pmm
 * uncertainty's and pmm mc's "N/N draws" line was missing then). */
#include "check.h"
#include "parallel.h"

#include <pmm/error.h>

#include <pthread.h>
#include <stdatomic.h>
#include <string.h>
#include <time.h>

typedef struct {
	pthread_t caller;
	int nthreads;
	atomic_int other_started;
	atomic_int runs[64];
	size_t fail_at[2];       /* items that fail (SIZE_MAX: none) */
	size_t calls, whole, last_done, last_total, off_thread;
} job_state;

static void pause_ms(long ms)
{
	struct timespec ts = {0, ms * 1000000L};
	nanosleep(&ts, NULL);
}

/* The other threads' items are slow and the calling thread waits for one
 * of them to have started: the last chunk is then another thread's. */
static int item(void *user, void *ws, size_t i)
{
	(void)ws;
	job_state *s = user;
	atomic_fetch_add(&s->runs[i], 1);
	if (!pthread_equal(pthread_self(), s->caller)) {
		atomic_store(&s->other_started, 1);
		pause_ms(30);
	} else if (s->nthreads > 1) {
		for (int k = 0; k < 2000 && !atomic_load(&s->other_started); k++)
			pause_ms(1);
	}
	return i == s->fail_at[0] || i == s->fail_at[1] ? PMM_EDATA : PMM_OK;
}

static int progress(void *user, size_t done, size_t total)
{
	job_state *s = user;
	s->calls++;
	s->whole += done == total;
	s->last_done = done;
	s->last_total = total;
	s->off_thread += !pthread_equal(pthread_self(), s->caller);
	return 0;
}

static void reset(job_state *s, int nthreads)
{
	memset(s, 0, sizeof *s);
	s->caller = pthread_self();
	s->nthreads = nthreads;
	s->fail_at[0] = s->fail_at[1] = (size_t)-1;
}

static void progress_ends_whole(void)
{
	for (int nthreads = 1; nthreads <= 4; nthreads++) {
		job_state s;
		reset(&s, nthreads);
		pmm_parallel_job job = {.n = 16, .chunk = 1, .nthreads = nthreads, .fn = item, .user = &s,
					.progress = progress, .puser = &s};
		int st = pmm_parallel_run(&job, NULL);
		CHECK(st == PMM_OK, "%d threads: status %d", nthreads, st);
		int once = 1;
		for (size_t i = 0; i < 16; i++)
			once &= atomic_load(&s.runs[i]) == 1;
		CHECK(once, "%d threads: every item ran once", nthreads);
		CHECK(s.last_done == 16 && s.last_total == 16, "%d threads: the last progress call is %zu/%zu",
		      nthreads, s.last_done, s.last_total);
		CHECK(s.whole == 1, "%d threads: %zu calls with done == total", nthreads, s.whole);
		CHECK(s.off_thread == 0, "%d threads: %zu progress calls off the calling thread", nthreads,
		      s.off_thread);
	}
}

static void lowest_failure(void)
{
	for (int nthreads = 1; nthreads <= 4; nthreads++) {
		job_state s;
		reset(&s, nthreads);
		s.fail_at[0] = 11;
		s.fail_at[1] = 5;
		size_t at = 0;
		pmm_parallel_job job = {.n = 16, .chunk = 2, .nthreads = nthreads, .fn = item, .user = &s,
					.progress = progress, .puser = &s};
		int st = pmm_parallel_run(&job, &at);
		CHECK(st == PMM_EDATA, "%d threads: status %d", nthreads, st);
		CHECK(at == 5, "%d threads: failed at %zu, expected 5", nthreads, at);
		CHECK(s.whole == 0, "%d threads: a stopped loop reported itself whole", nthreads);
	}
}

static void empty_and_range(void)
{
	job_state s;
	reset(&s, 2);
	pmm_parallel_job job = {.n = 0, .chunk = 1, .nthreads = 2, .fn = item, .user = &s,
				.progress = progress, .puser = &s};
	CHECK(pmm_parallel_run(&job, NULL) == PMM_OK, "an empty loop");
	CHECK(s.calls == 0, "an empty loop: %zu progress calls", s.calls);
	job.nthreads = PMM_MAX_THREADS + 1;
	job.n = 4;
	CHECK(pmm_parallel_run(&job, NULL) == PMM_ERANGE, "too many threads");
}

int main(void)
{
	static check_step *const steps[] = {progress_ends_whole, lowest_failure, empty_and_range};
	return check_run(CHECK_STEPS(steps));
}
