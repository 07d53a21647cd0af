/* Benchmark of the Monte Carlo: draws per second for the full-scale 35 deg
 * turning circle of the Esso Osaka model fitted from the shipped simulated
 * campaign (deep water, sequential fit, covariance draws), on 1 and on 2
 * threads, with the cost split into the draw itself, the ship compile and
 * the simulation. The goal: 100 000 draws in under 10 s on the
 * 2-core machine. Usage: bench_mc [CAMPAIGN] [DRAWS] [H/T]. */
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/mc.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

static int run(const pmm_mc_source *src, size_t n, int threads)
{
	pmm_mc_opts o;
	pmm_mc_default(&o);
	o.ndraws = n;
	o.nthreads = threads;
	o.nman = 1;
	pmm_sim_manoeuvre_default(&o.man[0], PMM_SIM_TURN);
	pmm_mc_result *r;
	pmm_error err = {0};
	double t0 = bench_wall();
	int st = pmm_mc_run(src, &o, &r, &err);
	double t = bench_wall() - t0;
	if (st) {
		fprintf(stderr, "bench_mc: %s\n", err.text);
		return 1;
	}
	const pmm_mc_manoeuvre *M = &r->man[0];
	double td = NAN, sd = NAN;
	for (size_t k = 0; k < M->nmeasure; k++)
		if (M->stat[k].name[0] == 't' && M->stat[k].name[1] == 'a') {
			td = M->stat[k].mean / r->L;
			sd = M->stat[k].sd / r->L;
		}
	printf("turn 35 deg, %zu draws, %d thread%s: %.3f s, %.0f draws/s; tactical diameter %.4f +- %.4f L; "
	       "%zu diverged, %zu failed, %zu invalid\n", n, threads, threads > 1 ? "s" : "", t, n / t, td, sd,
	       M->n_diverged, M->n_failed, r->n_invalid);
	pmm_mc_result_free(r);
	return 0;
}

/* The parts of one draw, timed on one thread. */
static void parts(const pmm_mc_source *src, size_t n)
{
	size_t k = pmm_mc_source_ncoef(src);
	double *coef = malloc(k * sizeof *coef);
	double t0 = bench_wall();
	for (size_t i = 0; i < n; i++)
		pmm_mc_source_draw(src, 1, i, coef);
	double t1 = bench_wall();
	size_t cond;
	const pmm_model *m = pmm_mc_source_model(src, &cond);
	for (size_t i = 0; i < n; i++) {
		pmm_sim_ship *s;
		if (pmm_sim_ship_new(m, cond, &s, NULL) == PMM_OK)
			pmm_sim_ship_free(s);
	}
	double t2 = bench_wall();
	printf("per draw: coefficients %.2f us, ship compile %.2f us (%zu coefficients)\n",
	       1e6 * (t1 - t0) / n, 1e6 * (t2 - t1) / n, k);
	free(coef);
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "testdata/esso-osaka/campaign/campaign.ini";
	size_t n = argc > 2 ? (size_t)atol(argv[2]) : 20000;
	double ht = argc > 3 ? atof(argv[3]) : 11.9;
	pmm_campaign *c;
	pmm_error err = {0};
	if (pmm_campaign_read(path, &c, &err))
		return bench_fail("bench_mc", path, err.text);
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	pmm_campaign_fit *f;
	if (pmm_campaign_fit_run(c, &fo, &f, &err)) {
		fprintf(stderr, "bench_mc: fit: %s\n", err.text);
		return 1;
	}
	size_t k = 0;
	while (k < f->ncond && fabs(f->cond[k].h_T - ht) > 1e-6)
		k++;
	pmm_mc_source *src;
	if (k == f->ncond || pmm_mc_source_covariance(f, k, &src, &err)) {
		fprintf(stderr, "bench_mc: no condition h/T %g or no covariance\n", ht);
		return 1;
	}
	parts(src, 2000);
	int rc = run(src, n / 4, 1) || run(src, n, 2);
	pmm_mc_source_free(src);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	return rc;
}
