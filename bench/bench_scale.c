/* Benchmark (issue 9, scale): a model with 60 candidate terms fitted to 10^6
 * rows still fits. The design is stacked like a multi-mode campaign: six
 * modes in blocks of rows, each mode exciting 12 of the 60 terms (its own 10
 * and two shared), so it is mostly zeros; it is built in compressed-column
 * form and solved by the sparse path with full statistics. Prints the time,
 * the peak RSS and the worst coefficient error against the truth.
 * Usage: bench_scale [rows (default 1000000)] */
#include <pmm/regress.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "bench.h"

#define P 60
#define MODES 6

static double unif(uint64_t *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*s >> 11) / 9007199254740992.0 - 0.5;
}

/* Does column j take part in mode m? Its own ten, and columns 0 and 1 (the
 * terms every mode shares, like v and the constant). */
static int in_mode(int j, int m)
{
	return j < 2 || (j - 2) / 10 == m || (m == MODES - 1 && j >= 52);
}

int main(int argc, char **argv)
{
	size_t n = argc > 1 ? (size_t)atol(argv[1]) : 1000000;
	size_t block = n / MODES;
	double truth[P];
	for (int j = 0; j < P; j++)
		truth[j] = 1.0 + 0.1 * j;
	pmm_regress_csc A = {.nrow = n, .ncol = P};
	A.colptr = malloc((P + 1) * sizeof *A.colptr);
	size_t nnz = 0;
	for (int j = 0; j < P; j++)
		for (int m = 0; m < MODES; m++)
			nnz += in_mode(j, m) ? (m == MODES - 1 ? n - m * block : block) : 0;
	A.rowind = malloc(nnz * sizeof *A.rowind);
	A.values = malloc(nnz * sizeof *A.values);
	double *y = calloc(n, sizeof *y);
	if (!A.colptr || !A.rowind || !A.values || !y) {
		fprintf(stderr, "out of memory\n");
		return 1;
	}
	uint64_t s = 42;
	size_t k = 0;
	for (int j = 0; j < P; j++) {
		A.colptr[j] = (long)k;
		for (size_t i = 0; i < n; i++) {
			int m = (int)(i / block < MODES ? i / block : MODES - 1);
			if (!in_mode(j, m))
				continue;
			double x = unif(&s);
			A.rowind[k] = (long)i;
			A.values[k++] = x;
			y[i] += truth[j] * x;
		}
	}
	A.colptr[P] = (long)k;
	for (size_t i = 0; i < n; i++)
		y[i] += 1e-3 * unif(&s);
	pmm_regress_input in = {.n = n, .p = P, .A = &A, .y = y, .alpha = 0.05};
	pmm_regress_result *res = NULL;
	pmm_error e = {0};
	double t0 = bench_wall();
	int st = pmm_regress_sparse(&in, &res, &e);
	double dt = bench_wall() - t0;
	if (st != PMM_OK) {
		fprintf(stderr, "fit failed: %s\n", e.text);
		return 1;
	}
	double worst = 0;
	for (int j = 0; j < P; j++)
		worst = fmax(worst, fabs(res->coef[j].value - truth[j]));
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	printf("scale: %d terms x %zu rows (%zu nonzeros, %.0f %% zeros): sparse fit with full statistics in "
	       "%.2f s, rank %zu, worst |coefficient error| %.2g (noise 1e-3), peak RSS %.0f MiB\n",
	       P, n, nnz, 100.0 * (1.0 - (double)nnz / ((double)n * P)), dt, res->rank, worst,
	       ru.ru_maxrss / 1024.0);
	pmm_regress_result_free(res);
	free(A.colptr);
	free(A.rowind);
	free(A.values);
	free(y);
	return worst < 1e-3 ? 0 : 1;
}
