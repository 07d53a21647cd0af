/* bench_select: the all-subsets search (branch and bound) over 20, 24 and
 * 30 candidate terms of a yawing-moment design of 200 rows, best model of
 * each size, the figures issue 20 compares with R's leaps::regsubsets
 * (scripts/bench-compare.sh), and the exhaustive enumeration at 20 for
 * reference. The rows are random
 * mode-mix states (v, r, rudder angle, eta) seeded for repeatability, the
 * response a manoeuvring-model-like N' plus noise. Also times the PRESS
 * criterion (which works on the n-vectors, not the compressed triangle), the
 * hierarchical search and the stepwise search, for comparison. */
#include <pmm/select.h>

#include "select_private.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Wall-clock time, or the process's CPU time when PMM_BENCH_CLOCK=cpu
 * (scripts/bench-compare.sh: on a shared machine, the work done rather
 * than the time waited for a core). */
static double now(void)
{
	struct timespec t;
	const char *c = getenv("PMM_BENCH_CLOCK");
	clock_gettime(c && strcmp(c, "cpu") == 0 ? CLOCK_PROCESS_CPUTIME_ID : CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double u01(uint64_t *s)
{
	*s += 0x9E3779B97F4A7C15ull;
	uint64_t z = *s;
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
	z ^= z >> 31;
	return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

/* 30 candidate terms of the N equation (odd in v, r, d); the first P of
 * them make the design of P candidates. */
enum { PMAX = 30 };
static const char *const TERMS[PMAX] = {
	"0",   "n",    "v",    "r",    "d",   "vn",  "rn",  "dn",  "v|v|", "r|r|",
	"d|d|", "vvr", "vrr",  "vvv",  "rrr", "ddd", "v|r|", "|v|r", "vnn", "dnn",
	"rnn", "vvd",  "vdd",  "rrd",  "rdd", "vrd", "v|v|n", "r|r|n", "d|d|n", "vvvn"};

static pmm_design *make_design(size_t n, size_t p)
{
	pmm_term t[PMAX];
	for (size_t j = 0; j < p; j++)
		if (pmm_term_parse(TERMS[j], &t[j], NULL) != PMM_OK)
			return NULL;
	pmm_design *d = pmm_design_new(PMM_EQ_N, t, p);
	if (!d)
		return NULL;
	d->n = d->cap = n;
	d->X = malloc(n * p * sizeof *d->X);
	d->y = malloc(n * sizeof *d->y);
	if (!d->X || !d->y) {
		pmm_design_free(d);
		return NULL;
	}
	uint64_t s = 42;
	for (size_t i = 0; i < n; i++) {
		pmm_state st = {0};
		st.v = 0.3 * (2.0 * u01(&s) - 1.0);
		st.r = 0.6 * (2.0 * u01(&s) - 1.0);
		st.d = 0.6 * (2.0 * u01(&s) - 1.0);
		st.n = 0.5 + u01(&s);
		for (size_t j = 0; j < p; j++)
			d->X[i * p + j] = pmm_term_value(&t[j], &st);
		double noise = 1e-4 * sqrt(-2.0 * log(u01(&s))) * cos(2.0 * M_PI * u01(&s));
		d->y[i] = -2e-5 - 2e-5 * st.n - 1680e-5 * st.v - 348e-5 * st.r - 160e-5 * st.d +
			  135e-5 * st.v * st.n - 100e-5 * st.d * st.n + 364e-5 * st.v * fabs(st.v) -
			  316e-5 * st.r * fabs(st.r) - 3000e-5 * st.v * st.v * st.r + noise;
	}
	return d;
}

/* The design as CSV (header: the term names, then y), for the peers of
 * scripts/bench-compare.sh: the same numbers, to 17 digits. */
static int write_csv(const pmm_design *d, const char *path)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return 1;
	for (size_t j = 0; j < d->p; j++)
		fprintf(f, "x%zu,", j + 1);
	fprintf(f, "y\n");
	for (size_t i = 0; i < d->n; i++) {
		for (size_t j = 0; j < d->p; j++)
			fprintf(f, "%.17g,", d->X[i * d->p + j]);
		fprintf(f, "%.17g\n", d->y[i]);
	}
	return fclose(f) != 0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* How median_subsets runs the search: pmm_select (branch and bound, every
 * kept model refitted with full statistics), the exhaustive reference, or
 * the branch and bound alone, with the RSS of the kept models and no refits
 * (what leaps::regsubsets and its summary return: like for like). */
enum { RUN_SELECT, RUN_EXHAUSTIVE, RUN_RSS_ONLY };

/* Median time of `rounds` runs of the all-subsets search, best model of
 * each size (leaps' nbest = 1). The constant (column 0) is a candidate like
 * the others (leaps: intercept = FALSE, all the columns), or forced in
 * (leaps' default intercept = TRUE on the other columns). */
static double median_subsets(const pmm_design *d, int mode, int rounds, int force_constant,
			     size_t *visited)
{
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.intercept_col = 0;
	o.best_per_size = 1;
	unsigned char force[PMAX] = {1}; /* the constant, term "0" */
	if (force_constant)
		o.force_in = force;
	double t[64];
	for (int k = 0; k < rounds; k++) {
		pmm_select_result *r = NULL;
		pmm_error err = {0};
		double t0 = now();
		int status = mode == RUN_EXHAUSTIVE ? pmm_select_run_exhaustive_(d, &o, &r, &err)
			     : mode == RUN_RSS_ONLY ? pmm_select_run_rss_only_(d, &o, &r, &err)
						    : pmm_select(d, &o, &r, &err);
		t[k] = now() - t0;
		if (status != PMM_OK) {
			fprintf(stderr, "bench_select: %s\n", err.text);
			return NAN;
		}
		*visited = r->n_evaluated;
		pmm_select_result_free(r);
	}
	qsort(t, (size_t)rounds, sizeof *t, cmp_double);
	return t[rounds / 2];
}

/* Median time of `rounds` runs of a one-term-at-a-time search (stepwise
 * or backward), each of its models refitted from the updated QR (as
 * pmm_select does) or from scratch (the reference); *models is the
 * number of models on the path. */
static double median_path(const pmm_design *d, pmm_select_method method, int scratch,
			  int rounds, size_t *models)
{
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = method;
	o.intercept_col = 0;
	double t[64];
	for (int k = 0; k < rounds; k++) {
		pmm_select_result *r = NULL;
		pmm_error err = {0};
		double t0 = now();
		int reps = 0;
		do { /* at least 20 ms a round: one path takes about a millisecond */
			pmm_select_result_free(r);
			r = NULL;
			int status = scratch ? pmm_select_run_scratch_(d, &o, &r, &err)
					     : pmm_select(d, &o, &r, &err);
			if (status != PMM_OK) {
				fprintf(stderr, "bench_select: %s\n", err.text);
				return NAN;
			}
			reps++;
		} while (now() - t0 < 0.02);
		t[k] = (now() - t0) / reps;
		*models = r->nstep;
		pmm_select_result_free(r);
	}
	qsort(t, (size_t)rounds, sizeof *t, cmp_double);
	return t[rounds / 2];
}

/* Stepwise and backward, refitted from scratch and from the updated QR,
 * at 20 and 30 candidates: paths per second and models refitted per
 * second. */
static int bench_paths(int rounds, size_t rows)
{
	static const size_t sizes[2] = {20, 30};
	static const pmm_select_method methods[2] = {PMM_SELECT_STEPWISE, PMM_SELECT_BACKWARD};
	static const char *const mname[2] = {"stepwise", "backward"};
	int bad = 0;
	for (int s = 0; s < 2; s++) {
		pmm_design *d = make_design(rows, sizes[s]);
		if (!d)
			return 1;
		for (int m = 0; m < 2; m++) {
			size_t k0 = 0, k1 = 0;
			double t0 = median_path(d, methods[m], 1, rounds, &k0);
			double t1 = median_path(d, methods[m], 0, rounds, &k1);
			printf("%s %zu candidates, %zu rows: %8.1f paths/s from scratch, %8.1f updated "
			       "(%.2fx; %zu models a path, %.0f -> %.0f models/s)\n", mname[m],
			       sizes[s], rows, 1.0 / t0, 1.0 / t1, t0 / t1, k1, (double)k0 / t0,
			       (double)k1 / t1);
			bad |= isnan(t0) || isnan(t1) || k0 != k1;
		}
		pmm_design_free(d);
	}
	return bad;
}

static int time_one(const pmm_design *d, const char *label, pmm_select_opts *o)
{
	pmm_select_result *r = NULL;
	pmm_error err = {0};
	double t0 = now();
	int status = pmm_select(d, o, &r, &err);
	double dt = now() - t0;
	if (status != PMM_OK) {
		fprintf(stderr, "bench_select: %s: %s\n", label, err.text);
		return 1;
	}
	const pmm_select_step *c = &r->step[r->chosen];
	printf("%-34s %8.3f s  %10zu models  %12.0f models/s  chosen %zu terms:", label, dt,
	       r->n_evaluated, (double)r->n_evaluated / dt, c->k);
	for (size_t j = 0; j < d->p; j++)
		if (c->in[j])
			printf(" %s", d->name[j]);
	printf("\n");
	pmm_select_result_free(r);
	return 0;
}

/* Usage: bench_select [--csv DIR] [--only P] [--rounds R] [--force-constant]
 * [--paths]. --csv writes the designs of 20, 24 and 30 candidates to
 * DIR/subsets_P.csv; --only times the all-subsets search of P candidates
 * alone (for bench-compare); --force-constant forces the constant in (P - 1
 * candidates searched, as leaps' default intercept); --paths times stepwise
 * and backward alone, on designs of --rows rows (200). */
int main(int argc, char **argv)
{
	const char *csv = NULL;
	int only = 0, rounds = 5, paths = 0, rows = 200, force_constant = 0;
	for (int a = 1; a < argc; a++) {
		if (strcmp(argv[a], "--csv") == 0 && a + 1 < argc)
			csv = argv[++a];
		else if (strcmp(argv[a], "--only") == 0 && a + 1 < argc)
			only = atoi(argv[++a]);
		else if (strcmp(argv[a], "--rounds") == 0 && a + 1 < argc)
			rounds = atoi(argv[++a]);
		else if (strcmp(argv[a], "--paths") == 0)
			paths = 1;
		else if (strcmp(argv[a], "--force-constant") == 0)
			force_constant = 1;
		else if (strcmp(argv[a], "--rows") == 0 && a + 1 < argc)
			rows = atoi(argv[++a]);
		else {
			fprintf(stderr, "usage: bench_select [--csv DIR] [--only 1..30] [--rounds 1..63] [--force-constant] [--paths [--rows N]]\n");
			return 2;
		}
	}
	if (only < 0 || only > PMAX || rounds < 1 || rounds > 63 || rows < 40) {
		fprintf(stderr, "bench_select: --only 1..30, --rounds 1..63, --rows >= 40\n");
		return 2;
	}
	if (paths)
		return bench_paths(rounds, (size_t)rows);
	static const size_t sizes[3] = {20, 24, 30};
	int bad = 0;
	for (int k = 0; k < 3; k++) {
		size_t p = sizes[k];
		if (only && (size_t)only != p)
			continue;
		pmm_design *d = make_design(200, p);
		if (!d) {
			fprintf(stderr, "bench_select: out of memory\n");
			return 1;
		}
		if (csv) {
			char path[4096];
			snprintf(path, sizeof path, "%s/subsets_%zu.csv", csv, p);
			if (write_csv(d, path)) {
				fprintf(stderr, "bench_select: cannot write %s\n", path);
				bad = 1;
			}
		}
		size_t visited = 0;
		double t = median_subsets(d, RUN_SELECT, rounds, force_constant, &visited);
		const char *fc = force_constant ? " (constant forced in)" : "";
		printf("subsets %zu candidates%s, 200 rows, best of each size: %.6f s "
		       "(branch and bound, median of %d, %zu models)\n", p, fc, t, rounds, visited);
		double ts = median_subsets(d, RUN_RSS_ONLY, rounds, force_constant, &visited);
		printf("subsets %zu candidates%s, 200 rows, best of each size, RSS only: %.6f s "
		       "(search, no refits, median of %d, %zu models)\n", p, fc, ts, rounds, visited);
		bad |= isnan(ts);
		if (!only && p == 20) {
			double te = median_subsets(d, RUN_EXHAUSTIVE, 1, 0, &visited);
			printf("subsets %zu candidates, exhaustive reference: %.6f s (%zu models)\n",
			       p, te, visited);
		}
		bad |= isnan(t);
		pmm_design_free(d);
	}
	if (only)
		return bad;
	pmm_design *d = make_design(200, 20);
	if (!d)
		return 1;
	printf("all subsets of %zu candidate terms, %zu rows (N equation)\n", d->p, d->n);
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.intercept_col = 0;
	bad |= time_one(d, "subsets, BIC, best 3 per size", &o);
	o.criterion = PMM_CRIT_PRESS;
	bad |= time_one(d, "subsets, PRESS (n-vectors)", &o);
	o.criterion = PMM_CRIT_BIC;
	o.hierarchy = 1;
	bad |= time_one(d, "subsets, BIC, hierarchy", &o);
	o.hierarchy = 0;
	o.method = PMM_SELECT_STEPWISE;
	bad |= time_one(d, "stepwise (partial F)", &o);
	o.method = PMM_SELECT_BACKWARD;
	bad |= time_one(d, "backward (t)", &o);
	pmm_design_free(d);
	if (!only)
		bad |= bench_paths(rounds, 200);
	return bad;
}
