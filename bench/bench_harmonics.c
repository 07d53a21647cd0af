/* Benchmark: throughput of pmm_harmonics_fit (K = 3) on 8 channels and on one
 * channel of 2 million samples each, and the time of pmm_harmonics_estimate_omega.
 * Usage: bench_harmonics [million samples] [repeats]. Each figure is the best
 * of the repeats (CLOCK_MONOTONIC). "Samples/s per channel" counts channel
 * samples: n * nch / time, so 8 channels sharing one time base count 8 times;
 * the time-base rate n / time is printed beside it. */
#include <pmm/error.h>
#include <pmm/harmonics.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

#define NCH 8
#define TWO_PI 6.283185307179586

/* A PMM-like record: 50 Hz, a 16.7 s period, each channel a mean, three
 * harmonics and a little deterministic "noise". */
static void fill(double *t, double **x, size_t n, double omega)
{
	unsigned long long s = 0x9E3779B97F4A7C15ull;
	for (size_t i = 0; i < n; i++) {
		t[i] = 0.02 * (double)i;
		double th = omega * t[i];
		for (int c = 0; c < NCH; c++) {
			s ^= s << 13;
			s ^= s >> 7;
			s ^= s << 17;
			double u = (double)(s >> 11) * 0x1p-53 - 0.5;
			x[c][i] = 10.0 * c + (1.0 + c) * cos(th + 0.3 * c) +
				  0.2 * sin(2.0 * th) + 0.05 * cos(3.0 * th - c) + 0.01 * u;
		}
	}
}

/* One timed call, fit or frequency estimate, over a record's channels. */
struct call {
	const double *t;
	size_t n;
	const double *const *x;
	size_t nch;
	double omega;
	pmm_fourier *out; /* the fit's result */
	double *w;        /* the estimate's result */
};

static int fit(const struct call *c)
{
	return pmm_harmonics_fit(c->t, c->n, c->x, c->nch, c->omega, 0.0, 3, c->out);
}

static int estimate(const struct call *c)
{
	return pmm_harmonics_estimate_omega(c->t, c->n, c->x[0], c->omega, 0.1, 3, c->w);
}

/* Best wall time of `reps` calls; a failed call ends the program. */
static double best_time(int (*run)(const struct call *), const struct call *c, int reps, const char *what)
{
	double best = INFINITY;
	for (int r = 0; r < reps; r++) {
		double t0 = bench_wall();
		int rc = run(c);
		double dt = bench_wall() - t0;
		if (rc != PMM_OK) {
			fprintf(stderr, "bench_harmonics: %s failed: %s\n", what, pmm_error_string(rc));
			exit(1);
		}
		if (dt < best)
			best = dt;
	}
	return best;
}

/* Best wall time of `reps` fits of nch channels. */
static double time_fit(const double *t, size_t n, double *const *x, size_t nch,
		       double omega, int reps, pmm_fourier *out)
{
	const struct call c = {t, n, (const double *const *)x, nch, omega, out, NULL};
	return best_time(fit, &c, reps, "fit");
}

static double time_omega(const double *t, size_t n, const double *x, double omega0,
			 int reps, double *omega)
{
	const double *const xs[1] = {x};
	const struct call c = {t, n, xs, 1, omega0, NULL, omega};
	return best_time(estimate, &c, reps, "omega");
}

int main(int argc, char **argv)
{
	double mega = argc > 1 ? atof(argv[1]) : 2.0;
	int reps = argc > 2 ? atoi(argv[2]) : 5;
	if (!(mega > 0.0) || reps < 1) {
		fprintf(stderr, "usage: bench_harmonics [million samples] [repeats]\n");
		return 2;
	}
	size_t n = (size_t)(mega * 1e6);
	const double omega = TWO_PI / 16.7;
	double *t = malloc(n * sizeof *t);
	double *x[NCH];
	int ok = t != NULL;
	for (int c = 0; c < NCH; c++)
		ok &= (x[c] = malloc(n * sizeof *x[c])) != NULL;
	if (!ok) {
		fprintf(stderr, "bench_harmonics: out of memory\n");
		return 1;
	}
	fill(t, x, n, omega);
	pmm_fourier out[NCH];

	double t8 = time_fit(t, n, x, NCH, omega, reps, out);
	printf("harmonic fit: %.1f million samples/s per channel (K=3, %d channels; "
	       "%.1f million time samples/s, %.1f ms per fit)\n",
	       (double)n * NCH / t8 / 1e6, NCH, (double)n / t8 / 1e6, 1e3 * t8);
	double t1 = time_fit(t, n, x, 1, omega, reps, out);
	printf("harmonic fit: %.1f million samples/s per channel (K=3, 1 channel; %.1f ms per fit)\n",
	       (double)n / t1 / 1e6, 1e3 * t1);
	printf("check: channel 0 a1 = %.6f (expected %.6f), b1 = %.6f (expected %.6f)\n",
	       out[0].a[1], 1.0, out[0].b[1], 0.0);

	/* The frequency estimate on a typical run length and on the long record. */
	size_t n_run = n < 20000 ? n : 20000;
	double w;
	double to = time_omega(t, n_run, x[1], omega * 1.05, reps, &w);
	printf("estimate omega: %.2f ms for %zu samples (K=3, range +-10%%; "
	       "relative error %.1e)\n", 1e3 * to, n_run, fabs(w / omega - 1.0));
	to = time_omega(t, n, x[1], omega * 1.05, 1, &w);
	printf("estimate omega: %.2f ms for %zu samples (K=3, range +-10%%; "
	       "relative error %.1e)\n", 1e3 * to, n, fabs(w / omega - 1.0));

	for (int c = 0; c < NCH; c++)
		free(x[c]);
	free(t);
	return 0;
}
