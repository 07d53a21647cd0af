/* Benchmark of the least-squares module (a program, not a test):
 *  1. dense fits per second with full statistics for a 10 000 x 20 design
 *     (refinement by the rule, always, never; medians of rounds);
 *  2. dense versus sparse time and peak memory for a stacked multi-mode
 *     design of 10^6 rows x 30 columns, ~8 nonzeros per row, each engine
 *     in its own forked child so that each peak RSS (ru_maxrss) is its own,
 *     then both peaks on one line;
 *  3. the RSS workspace: all 2^20 - 1 subsets of 20 candidate columns,
 *     as all-subsets selection will ask.
 * Usage: see main (default: everything, 10^6 stacked rows). */
#include <pmm/regress.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench.h"

static double peak_mib(void)
{
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	return (double)ru.ru_maxrss / 1024.0; /* Linux: KiB */
}

static double noise(uint64_t *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*s >> 11) / 9007199254740992.0 - 0.5;
}

/* A dense design like a fitted cubic model: intercept, then products of
 * three state variables. */
static void dense_design(size_t n, size_t p, double *X, double *y)
{
	uint64_t s = 42;
	for (size_t i = 0; i < n; i++) {
		double v = noise(&s), r = noise(&s), d = noise(&s), acc = 0.0;
		double base[3] = {v, r, d};
		double *row = X + i * p;
		row[0] = 1.0;
		for (size_t j = 1; j < p; j++) {
			double a = base[j % 3], b = base[(j / 3) % 3], c = base[(j / 9) % 3];
			row[j] = j < 4 ? a : j < 10 ? a * b : a * b * c;
			row[j] += 0.01 * noise(&s); /* keep the columns independent */
			acc += row[j] / (double)j;
		}
		y[i] = 0.3 + acc + 0.01 * noise(&s);
	}
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Writes n doubles, raw little-endian (the peers read them with
 * numpy.fromfile and R's readBin). */
static int write_raw(const char *dir, const char *name, const double *v, size_t n)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *f = fopen(path, "wb");
	if (!f)
		return 1;
	size_t got = fwrite(v, sizeof *v, n, f);
	return (fclose(f) != 0) | (got != n);
}

/* Fits per second of the dense 10 000 x 20 fit with full statistics: the
 * median over `rounds` rounds of 0.5 s each. */
static void bench_dense_rate(int rounds, const char *dir)
{
	const size_t n = 10000, p = 20;
	double *X = malloc(n * p * sizeof *X), *y = malloc(n * sizeof *y);
	if (!X || !y) {
		fprintf(stderr, "bench_regress: out of memory\n");
		exit(1);
	}
	dense_design(n, p, X, y);
	if (dir && (write_raw(dir, "dense_X.f64", X, n * p) || write_raw(dir, "dense_y.f64", y, n))) {
		fprintf(stderr, "bench_regress: cannot write to %s\n", dir);
		exit(1);
	}
	pmm_regress_input in = {.n = n, .p = p, .X = X, .y = y, .has_intercept = 1};
	const unsigned flags[3] = {0, PMM_REGRESS_ALWAYS_REFINE, PMM_REGRESS_NO_REFINE};
	const char *label[3] = {"full statistics, refinement by the rule",
				"full statistics, always refined",
				"full statistics, no refinement"};
	for (int f = 0; f < 3; f++) {
		in.flags = flags[f];
		double rate[64];
		int refined = 0;
		for (int k = 0; k < rounds; k++) {
			int fits = 0;
			double t0 = bench_clock(), t;
			do {
				pmm_regress_result *r = NULL;
				if (pmm_regress_dense(&in, &r, NULL) != PMM_OK) {
					fprintf(stderr, "bench_regress: dense fit failed\n");
					exit(1);
				}
				refined = r->refined;
				pmm_regress_result_free(r);
				fits++;
				t = bench_clock() - t0;
			} while (t < 0.5);
			rate[k] = fits / t;
		}
		qsort(rate, (size_t)rounds, sizeof *rate, cmp_double);
		printf("dense %zu x %zu (%s%s): %.1f fits/s (%.2f ms per fit, median of %d)\n", n,
		       p, label[f], f == 0 ? (refined ? ": refined" : ": not refined") : "",
		       rate[rounds / 2], 1e3 / rate[rounds / 2], rounds);
		if (dir)
			break; /* bench-compare: the default only */
	}
	free(X);
	free(y);
}

/* The stacked campaign: 6 modes in blocks of rows; a row of mode m has
 * the constant and 7 of the 29 terms, those of its mode. Built straight
 * into CSC (sparse) or row-major (dense). */
enum { SP = 30, MODES = 6, PER_MODE = 7 };

static size_t mode_col(size_t m, size_t t)
{
	return 1 + (m * 5 + t) % (SP - 1);
}

static double term_value(uint64_t *s)
{
	double v = noise(s);
	return v + 0.3 * v * v * v;
}

/* Row i of the stacked design, written through put(j, value) for its
 * nonzeros in increasing column order; returns y_i. The same seed gives
 * the same design whichever storage receives it. */
typedef struct sink {
	double *dense;           /* row-major n x SP, or NULL */
	pmm_regress_csc *A;      /* or CSC with per-column cursors */
	long *cur;
} sink;

static double stacked_row(size_t i, size_t n, uint64_t *s, sink *k)
{
	size_t m = i * MODES / n, cols[PER_MODE + 1];
	double vals[PER_MODE + 1], acc = 0.0;
	cols[0] = 0;
	vals[0] = 1.0;
	for (size_t t = 0; t < PER_MODE; t++) {
		cols[t + 1] = mode_col(m, t);
		vals[t + 1] = term_value(s);
		acc += vals[t + 1] * (double)(cols[t + 1] % 5 + 1);
	}
	for (size_t t = 0; t <= PER_MODE; t++) {
		if (k->dense) {
			k->dense[i * SP + cols[t]] = vals[t];
		} else {
			long at = k->cur[cols[t]]++;
			k->A->rowind[at] = (long)i;
			k->A->values[at] = vals[t];
		}
	}
	return 0.5 + acc + 0.05 * noise(s);
}

static void stacked_dense(size_t n, double *X, double *y)
{
	uint64_t s = 7;
	sink k = {X, NULL, NULL};
	memset(X, 0, n * SP * sizeof *X);
	for (size_t i = 0; i < n; i++)
		y[i] = stacked_row(i, n, &s, &k);
}

/* The same design straight into CSC (no dense copy ever exists): count
 * the nonzeros per column from the mode structure, then fill. */
static pmm_regress_csc *stacked_csc(size_t n, double *y)
{
	pmm_regress_csc *A = calloc(1, sizeof *A);
	long *cur = calloc(SP + 1, sizeof *cur);
	if (!A || !cur)
		return NULL;
	A->nrow = n;
	A->ncol = SP;
	A->colptr = calloc(SP + 1, sizeof *A->colptr);
	if (!A->colptr)
		return NULL;
	for (size_t i = 0; i < n; i++) {
		size_t m = i * MODES / n;
		A->colptr[1]++;
		for (size_t t = 0; t < PER_MODE; t++)
			A->colptr[mode_col(m, t) + 1]++;
	}
	for (size_t j = 0; j < SP; j++)
		A->colptr[j + 1] += A->colptr[j];
	size_t nnz = (size_t)A->colptr[SP];
	A->rowind = malloc(nnz * sizeof *A->rowind);
	A->values = malloc(nnz * sizeof *A->values);
	if (!A->rowind || !A->values)
		return NULL;
	memcpy(cur, A->colptr, (SP + 1) * sizeof *cur);
	uint64_t s = 7;
	sink k = {NULL, A, cur};
	for (size_t i = 0; i < n; i++)
		y[i] = stacked_row(i, n, &s, &k);
	free(cur);
	return A;
}

/* One engine in a child process: its own peak RSS. */
static void child_fit(size_t n, int sparse)
{
	double *X = NULL, *y = malloc(n * sizeof *y);
	pmm_regress_csc *A = NULL;
	if (!y)
		_exit(2);
	if (sparse) {
		A = stacked_csc(n, y);
		if (!A)
			_exit(2);
	} else {
		X = malloc(n * SP * sizeof *X);
		if (!X)
			_exit(2);
		stacked_dense(n, X, y);
	}
	double before = peak_mib();
	pmm_regress_input in = {.n = n, .p = SP, .X = X, .A = A, .y = y, .has_intercept = 1};
	pmm_regress_result *r = NULL;
	pmm_error err = {0};
	double t0 = bench_clock();
	int st = sparse ? pmm_regress_sparse(&in, &r, &err) : pmm_regress_dense(&in, &r, &err);
	double t = bench_clock() - t0;
	if (st != PMM_OK) {
		fprintf(stderr, "bench_regress: %s fit: %s\n", sparse ? "sparse" : "dense", err.text);
		_exit(1);
	}
	size_t nnz = A ? (size_t)A->colptr[SP] : n * SP;
	printf("%-6s %zu x %d (%zu stored values): %.2f s, peak RSS %.0f MiB "
	       "(%.0f MiB with the design alone), R^2 %.6f, s %.6g, cond %.3g\n",
	       sparse ? "sparse" : "dense", n, SP, nnz, t, peak_mib(), before,
	       r->r2, r->s, r->cond);
	fflush(stdout);
	pmm_regress_result_free(r);
	pmm_regress_csc_free(A);
	free(X);
	free(y);
	_exit(0);
}

/* Each engine in a child; wait4 gives each child's own peak RSS, so the
 * two can be compared on one line (the issue asks for sparse < dense). */
static void bench_stacked(size_t n, const char *dir)
{
	if (dir) { /* the design for the peers, as dense rows */
		double *X = malloc(n * SP * sizeof *X), *y = malloc(n * sizeof *y);
		if (!X || !y) {
			fprintf(stderr, "bench_regress: out of memory\n");
			exit(1);
		}
		stacked_dense(n, X, y);
		if (write_raw(dir, "stacked_X.f64", X, n * SP) ||
		    write_raw(dir, "stacked_y.f64", y, n)) {
			fprintf(stderr, "bench_regress: cannot write to %s\n", dir);
			exit(1);
		}
		free(X);
		free(y);
	}
	double peak[2] = {NAN, NAN};
	for (int sparse = 0; sparse < 2; sparse++) {
		fflush(stdout);
		pid_t pid = fork();
		if (pid < 0) {
			perror("bench_regress: fork");
			exit(1);
		}
		if (pid == 0)
			child_fit(n, sparse);
		int status = 0;
		struct rusage ru;
		if (wait4(pid, &status, 0, &ru) == pid && WIFEXITED(status) &&
		    WEXITSTATUS(status) == 0)
			peak[sparse] = (double)ru.ru_maxrss / 1024.0;
		else
			fprintf(stderr, "bench_regress: %s child failed (status %d)\n",
				sparse ? "sparse" : "dense", status);
	}
	printf("stacked %zu x %d peak RSS: dense %.0f MiB, sparse %.0f MiB "
	       "(sparse/dense %.2f)\n", n, SP, peak[0], peak[1], peak[1] / peak[0]);
}

static void bench_subsets(void)
{
	const size_t n = 500, p = 20;
	double *X = malloc(n * p * sizeof *X), *y = malloc(n * sizeof *y);
	if (!X || !y)
		exit(1);
	dense_design(n, p, X, y);
	pmm_regress_ws *ws = NULL;
	double t0 = bench_clock();
	if (pmm_regress_ws_new(X, y, n, p, &ws) != PMM_OK)
		exit(1);
	double talloc = bench_clock() - t0;
	const char *label[2] = {"fast (Gram Cholesky)", "accurate (QR)"};
	for (int m = 0; m < 2; m++) {
		size_t cols[20], singular = 0, count = 0;
		double best = INFINITY, rss;
		t0 = bench_clock();
		for (uint32_t mask = 1; mask < (1u << p); mask++) {
			size_t k = 0;
			for (size_t j = 0; j < p; j++)
				if (mask & (1u << j))
					cols[k++] = j;
			if (pmm_regress_ws_rss(ws, cols, k, (pmm_regress_rss_method)m, &rss) != PMM_OK)
				singular++;
			else if (rss < best)
				best = rss;
			count++;
		}
		double t = bench_clock() - t0;
		printf("all subsets of %zu columns (n = %zu), %s: %zu subsets in %.3f s "
		       "(%.2f us each; workspace %.2f ms), %zu refused, min RSS %.6g\n",
		       p, n, label[m], count, t, 1e6 * t / (double)count, 1e3 * talloc,
		       singular, best);
	}
	pmm_regress_ws_free(ws);
	free(X);
	free(y);
}

/* Usage: bench_regress [rows] | [--only dense|stacked|subsets] [--rows N]
 * [--rounds R] [--write DIR]. --write stores the dense 10 000 x 20 design
 * (dense_X.f64, dense_y.f64) and, with --only stacked, the stacked design
 * as dense rows (stacked_X.f64, stacked_y.f64) for scripts/bench-compare.sh. */
int main(int argc, char **argv)
{
	size_t n = 1000000;
	const char *only = NULL, *dir = NULL;
	int rounds = 3;
	for (int a = 1; a < argc; a++) {
		char *end;
		if (strcmp(argv[a], "--only") == 0 && a + 1 < argc) {
			only = argv[++a];
		} else if (strcmp(argv[a], "--write") == 0 && a + 1 < argc) {
			dir = argv[++a];
		} else if (strcmp(argv[a], "--rounds") == 0 && a + 1 < argc) {
			rounds = atoi(argv[++a]);
		} else {
			const char *v = strcmp(argv[a], "--rows") == 0 && a + 1 < argc ? argv[++a]
										: argv[a];
			unsigned long r = strtoul(v, &end, 10);
			if (*end || r < 100) {
				fprintf(stderr, "usage: bench_regress [rows >= 100] [--only dense|stacked|subsets] "
						"[--rounds 1..63] [--write DIR]\n");
				return 2;
			}
			n = r;
		}
	}
	if (rounds < 1 || rounds > 63 ||
	    (only && strcmp(only, "dense") && strcmp(only, "stacked") && strcmp(only, "subsets"))) {
		fprintf(stderr, "bench_regress: --only dense|stacked|subsets, --rounds 1..63\n");
		return 2;
	}
	if (!only || strcmp(only, "dense") == 0)
		bench_dense_rate(rounds, dir);
	if (!only || strcmp(only, "stacked") == 0)
		bench_stacked(n, only ? dir : NULL);
	if (!only || strcmp(only, "subsets") == 0)
		bench_subsets();
	return 0;
}
