/* The analysis of a campaign's runs on several threads (pmm_analysis_runs)
 * against the serial loop it replaces: on the shipped simulated Esso Osaka
 * campaign (246 runs) every result equals pmm_analysis_run's byte for byte
 * for 1, 2, 3 and 7 threads; with runs broken on purpose (their logs
 * pointed at missing files) the failure reported is the first in run order
 * whatever the threads, every run before it is analysed, and --keep-going
 * collects every failure with its own message. */
#include "check.h"

#include <pmm/condition.h>
#include <pmm/analysis.h>
#include <pmm/campaign.h>

#include <stdlib.h>
#include <string.h>

#define CAMPAIGN "testdata/esso-osaka/campaign/campaign.ini"

static pmm_run_result *serial;  /* pmm_analysis_run, run by run */

static void test_equal_to_serial(const pmm_campaign *c)
{
	pmm_error e = {0};
	for (size_t i = 0; i < c->nrun; i++)
		CHECK(pmm_analysis_run(c, &c->run[i], &serial[i], &e) == PMM_OK, "serial run %zu: %s", i, e.text);
	const int threads[] = {1, 2, 3, 7};
	pmm_run_result *res = malloc(c->nrun * sizeof *res);
	int *status = malloc(c->nrun * sizeof *status);
	for (int k = 0; k < 4; k++) {
		memset(res, 0xa5, c->nrun * sizeof *res);
		pmm_run_batch b = {.nthreads = threads[k], .res = res, .status = status};
		int st = pmm_analysis_runs(c, &b, &e);
		CHECK(st == PMM_OK, "%d threads: %s", threads[k], e.text);
		size_t differ = 0, failed = 0;
		for (size_t i = 0; i < c->nrun; i++) {
			differ += memcmp(&res[i], &serial[i], sizeof *res) != 0;
			failed += status[i] != PMM_OK;
		}
		CHECK(differ == 0, "%d threads: %zu of %zu results differ from the serial ones", threads[k], differ,
		      c->nrun);
		CHECK(failed == 0, "%d threads: %zu runs not ok", threads[k], failed);
		CHECK(res[c->nrun - 1].Y.in == serial[c->nrun - 1].Y.in, "the last run's Y' in-phase");
	}
	free(res);
	free(status);
}

/* Runs 5, 17 and 200 point at missing logs; only every third run from 3
 * on is selected, so 5 is not, and 17 is the first selected failure. */
static void test_failures(pmm_campaign *c)
{
	const size_t broken[] = {5, 17, 200};
	char saved[3][PMM_PATH_MAX];
	for (int k = 0; k < 3; k++) {
		memcpy(saved[k], c->run[broken[k]].file, PMM_PATH_MAX);
		snprintf(c->run[broken[k]].file, PMM_PATH_MAX, "testdata/no-such-dir/run-%zu.csv", broken[k]);
	}
	unsigned char *want = calloc(c->nrun, 1);
	for (size_t i = 3; i < c->nrun; i++)
		want[i] = i % 3 == 0 || i == 17 || i == 200;
	pmm_run_result *res = calloc(c->nrun, sizeof *res);
	int *status = calloc(c->nrun, sizeof *status);
	pmm_error *errs = calloc(c->nrun, sizeof *errs);
	for (int nthreads = 1; nthreads <= 4; nthreads++) {
		/* stop at the first failure */
		pmm_error e = {0};
		pmm_run_batch b = {.want = want, .nthreads = nthreads, .res = res, .status = status};
		int st = pmm_analysis_runs(c, &b, &e);
		CHECK(st == PMM_EIO, "%d threads, stop: status %d", nthreads, st);
		CHECK(strstr(e.text, "run-17.csv") || strstr(e.file, "run-17.csv"),
		      "%d threads: the first failure in run order is run 17's, not '%s' '%s'", nthreads, e.file,
		      e.text);
		size_t before = 0, mismatch = 0;
		for (size_t i = 0; i < 17; i++) {
			if (!want[i]) {
				mismatch += status[i] != PMM_RUN_NOT_ANALYSED;
				continue;
			}
			before++;
			mismatch += status[i] != PMM_OK || memcmp(&res[i], &serial[i], sizeof *res) != 0;
		}
		CHECK(before == 5 && mismatch == 0,
		      "%d threads: the %zu selected runs before the failure analysed as serially (%zu differ)",
		      nthreads, before, mismatch);
		CHECK(status[17] == PMM_EIO && status[5] == PMM_RUN_NOT_ANALYSED, "%d threads: status %d, %d",
		      nthreads, status[17], status[5]);

		/* keep going: every selected run, every failure with its message */
		memset(errs, 0, c->nrun * sizeof *errs);
		b.keep_going = 1;
		b.errs = errs;
		st = pmm_analysis_runs(c, &b, &e);
		CHECK(st == PMM_EIO && strstr(e.file, "run-17.csv"), "%d threads, keep going: %d %s", nthreads, st,
		      e.file);
		size_t ok = 0, bad = 0, skipped = 0;
		for (size_t i = 0; i < c->nrun; i++) {
			if (!want[i])
				skipped += status[i] == PMM_RUN_NOT_ANALYSED;
			else if (status[i] == PMM_OK)
				ok += memcmp(&res[i], &serial[i], sizeof *res) == 0;
			else
				bad++;
		}
		size_t nwant = 0;
		for (size_t i = 0; i < c->nrun; i++)
			nwant += want[i] != 0;
		CHECK(bad == 2 && ok == nwant - 2 && skipped == c->nrun - nwant,
		      "%d threads, keep going: %zu ok, %zu failed, %zu not selected of %zu", nthreads, ok, bad,
		      skipped, c->nrun);
		CHECK(strstr(errs[17].file, "run-17.csv") && strstr(errs[200].file, "run-200.csv") &&
			      errs[17].code == PMM_EIO && errs[200].code == PMM_EIO,
		      "%d threads: each failure keeps its own error ('%s', '%s')", nthreads, errs[17].file,
		      errs[200].file);
	}
	for (int k = 0; k < 3; k++)
		memcpy(c->run[broken[k]].file, saved[k], PMM_PATH_MAX);
	free(want);
	free(res);
	free(status);
	free(errs);
}

/* The astern rule: unflagged runs of the condition, all with eta < 0. */
static void test_regime(void)
{
	pmm_run_result r[4];
	memset(r, 0, sizeof r);
	for (int i = 0; i < 4; i++) {
		r[i].h_T = 1.5;
		r[i].Fn = 0.0319;
		r[i].eta = -1;
	}
	r[3].Fn = 0.0655;  /* another condition, ahead */
	r[3].eta = 1;
	CHECK(pmm_condition_regime(r, 4, 1.5, 0.0319) == PMM_REGIME_ASTERN, "all eta < 0: astern");
	CHECK(pmm_condition_regime(r, 4, 1.5, 0.0655) == PMM_REGIME_AHEAD, "eta 1: ahead");
	r[1].eta = 0;
	CHECK(pmm_condition_regime(r, 4, 1.5, 0.0319) == PMM_REGIME_AHEAD, "one run at eta 0: ahead");
	r[1].flags = PMM_FLAG_SNR;
	CHECK(pmm_condition_regime(r, 4, 1.5, 0.0319) == PMM_REGIME_ASTERN, "the flagged run does not count");
	r[0].flags = r[2].flags = PMM_FLAG_SNR;
	CHECK(pmm_condition_regime(r, 4, 1.5, 0.0319) == PMM_REGIME_AHEAD, "every run flagged: not astern");
	CHECK(pmm_condition_regime(r, 4, 11.9, 0.0319) == PMM_REGIME_AHEAD, "no run at all: not astern");
}

static void test_arguments(const pmm_campaign *c)
{
	pmm_error e = {0};
	pmm_run_result r;
	pmm_run_batch b = {.nthreads = PMM_MAX_THREADS + 1, .res = &r};
	CHECK(pmm_analysis_runs(c, &b, &e) == PMM_ERANGE && strstr(e.text, "threads"), "too many threads: %s",
	      e.text);
	b.res = NULL;
	b.nthreads = 1;
	CHECK(pmm_analysis_runs(c, &b, &e) == PMM_EINVAL, "no result array");
	CHECK(pmm_analysis_runs(NULL, &b, &e) == PMM_EINVAL, "no campaign");
}

int main(void)
{
	pmm_error e = {0};
	pmm_campaign *c = NULL;
	if (pmm_campaign_read(CAMPAIGN, &c, &e) != PMM_OK) {
		fprintf(stderr, "%s\n", e.text);
		return 1;
	}
	CHECK(c->nrun == 246, "the shipped campaign has %zu runs", c->nrun);
	serial = calloc(c->nrun, sizeof *serial);
	test_equal_to_serial(c);
	test_failures(c);
	test_arguments(c);
	test_regime();
	free(serial);
	pmm_campaign_free(c);
	return CHECK_DONE();
}
