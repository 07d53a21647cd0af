/* A test's campaign read and one of its runs analysed, each step a check:
 * the set-up the analysis tests share (test_analysis, test_daq_1khz). Static
 * inline functions, like check.h, so each test includes what it uses. */
#ifndef PMM_TEST_ANALYSED_H
#define PMM_TEST_ANALYSED_H

#include "check.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>

/* Reads the campaign at path; a failed read is a failed check (and NULL). */
static inline pmm_campaign *test_campaign_load(const char *path)
{
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	int st = pmm_campaign_read(path, &c, &e);
	CHECK(st == PMM_OK, "campaign %s: %s (line %ld)", path, e.text, e.line);
	return c;
}

/* Analyses run id of c into r: a run missing from c and a failed analysis
 * are failed checks. Returns the analysis's status, -1 for no such run. */
static inline int test_run_analyse(const pmm_campaign *c, const char *id, pmm_run_result *r)
{
	pmm_error e = {0};
	const pmm_run *run = pmm_campaign_find_run(c, id);
	CHECK(run != NULL, "run %s", id);
	if (!run)
		return -1;
	int st = pmm_analysis_run(c, run, r, &e);
	CHECK(st == PMM_OK, "run %s: %s", id, e.text);
	return st;
}

#endif
