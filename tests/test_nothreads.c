/* The threaded stages when no thread can be made (a process limit, a
 * sandbox): this program defines pthread_create itself, refusing every
 * thread with EAGAIN, and the executable's definition is the one libpmm's
 * calls reach. The calling thread must then do all the work: every item of
 * the loop runs once, and the analysis of the shipped campaign on "4
 * threads" equals the one on 1, byte for byte, with no error. */
#include "check.h"
#include "parallel.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

static int refused;

int pthread_create(pthread_t *thread, const pthread_attr_t *attr, void *(*start)(void *), void *arg)
{
	(void)thread;
	(void)attr;
	(void)start;
	(void)arg;
	refused++;
	return EAGAIN;
}

static int count_item(void *user, void *ws, size_t i)
{
	(void)ws;
	((int *)user)[i]++;
	return PMM_OK;
}

int main(void)
{
	int seen[100] = {0};
	pmm_parallel_job job = {.n = 100, .chunk = 7, .nthreads = 8, .fn = count_item, .user = seen};
	int st = pmm_parallel_run(&job, NULL);
	int once = 1;
	for (int i = 0; i < 100; i++)
		once &= seen[i] == 1;
	CHECK(st == PMM_OK && once, "every item once on the calling thread: status %d", st);
	CHECK(refused > 0, "the threads were asked for and refused (%d)", refused);

	pmm_error e = {0};
	pmm_campaign *c = NULL;
	if (pmm_campaign_read("testdata/esso-osaka/campaign/campaign.ini", &c, &e) != PMM_OK) {
		fprintf(stderr, "%s\n", e.text);
		return 1;
	}
	pmm_run_result *one = calloc(c->nrun, sizeof *one), *four = calloc(c->nrun, sizeof *four);
	pmm_run_batch b1 = {.nthreads = 1, .res = one}, b4 = {.nthreads = 4, .res = four};
	CHECK(pmm_analysis_runs(c, &b1, &e) == PMM_OK, "1 thread: %s", e.text);
	refused = 0;
	CHECK(pmm_analysis_runs(c, &b4, &e) == PMM_OK, "4 threads refused: %s", e.text);
	CHECK(refused == 1, "the first refusal ends the asking: %d", refused);
	size_t differ = 0;
	for (size_t i = 0; i < c->nrun; i++)
		differ += memcmp(&one[i], &four[i], sizeof *one) != 0;
	CHECK(differ == 0, "%zu of %zu runs differ", differ, c->nrun);
	free(one);
	free(four);
	pmm_campaign_free(c);
	return CHECK_DONE();
}
