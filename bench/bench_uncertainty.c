/* Benchmark of pmm uncertainty: the full table for the shipped Esso Osaka
 * campaign (every condition, every derivative, every run's components) with
 * the example inputs of testdata/esso-osaka/uncertainty.ini, by the linear
 * method alone and with the Monte Carlo through the whole chain (every run
 * analysed again from its log, every stage refitted, per draw). The issue's
 * goal: 1 000 draws in under 60 s on 2 cores. It prints the wall time and
 * the process's CPU time (on a shared machine the CPU time / threads is what
 * the cores would take on their own). Run from the source root.
 * Usage: bench_uncertainty [CAMPAIGN] [INPUTS] [DRAWS] [THREADS]. */
#include <pmm/campaign.h>
#include <pmm/uncertainty.h>

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

static int run(const pmm_campaign *c, const pmm_unc_spec *sp, size_t ndraws, int threads)
{
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.nthreads = threads;
	pmm_unc_opts o;
	pmm_unc_opts_default(&o);
	o.ndraws = ndraws;
	o.nthreads = threads;
	pmm_unc_result *r = NULL;
	pmm_error e = {0};
	double w0 = bench_wall(), c0 = bench_cpu();
	int st = pmm_uncertainty_run(c, sp, &fo, &o, &r, &e);
	double w = bench_wall() - w0, cpu = bench_cpu() - c0;
	if (st != PMM_OK) {
		fprintf(stderr, "bench_uncertainty: %s\n", e.text);
		return 1;
	}
	printf("%5zu draws, %d thread%s: %zu derivatives, %zu runs, %zu failed draws: wall %.2f s, CPU %.2f s "
	       "(CPU / threads %.2f s)\n", ndraws, threads, threads > 1 ? "s" : "", r->ncoef, r->nrun, r->n_failed,
	       w, cpu, cpu / threads);
	pmm_unc_result_free(r);
	return 0;
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "testdata/esso-osaka/campaign/campaign.ini";
	const char *inputs = argc > 2 ? argv[2] : "testdata/esso-osaka/uncertainty.ini";
	size_t n = argc > 3 ? (size_t)atol(argv[3]) : 1000;
	int threads = argc > 4 ? atoi(argv[4]) : 2;
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	if (pmm_campaign_read(path, &c, &e) != PMM_OK)
		return bench_fail("bench_uncertainty", path, e.text);
	pmm_unc_spec sp = c->uncertainty;
	if (pmm_unc_spec_read(inputs, &sp, &e) != PMM_OK) {
		fprintf(stderr, "bench_uncertainty: %s: %s\n", inputs, e.text);
		pmm_campaign_free(c);
		return 1;
	}
	printf("bench_uncertainty: %s with %s\n", path, inputs);
	int st = run(c, &sp, 0, threads);
	if (!st)
		st = run(c, &sp, n, threads);
	pmm_campaign_free(c);
	return st;
}
