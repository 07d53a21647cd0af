/* Benchmark: full Esso Osaka model evaluations per second on one core
 * (X', Y' and N', every term of Tables 3-5, deep water, labels exchanged) at
 * random states, through pmm_model_eval and pmm_model_eval_split, and the
 * term-by-term sum with pmm_term_value for comparison. The goal of issue 3
 * is at least 20 million pmm_model_eval calls per second.
 * Usage: bench_model_eval [model.csv [million evaluations]]. Without a file
 * it looks for testdata/esso-osaka/models/esso-osaka-exchanged.csv from the
 * source root, the build folder or its bench/ folder. Each figure is the
 * best of 5 repeats (CLOCK_MONOTONIC). */
#include <pmm/model.h>

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

#define NSTATES 4096
#define REPEATS 5

/* States of a manoeuvre's range: |v'| < 0.5, |r'| < 0.8, |delta| < 35 deg. */
static void fill_states(pmm_state *s, size_t n)
{
	unsigned long long x = 0x9E3779B97F4A7C15ull;
	double *p = &s[0].u;
	for (size_t i = 0; i < n * 8; i++) {
		x ^= x << 13;
		x ^= x >> 7;
		x ^= x << 17;
		p[i] = (double)(x >> 11) * 0x1p-53 - 0.5;
	}
	for (size_t i = 0; i < n; i++) {
		s[i].r *= 1.6;
		s[i].d *= 1.22;
		s[i].n += 1.0;
	}
}

static pmm_model *load(int argc, char **argv)
{
	static const char *const tries[] = {
		"testdata/esso-osaka/models/esso-osaka-exchanged.csv",
		"../testdata/esso-osaka/models/esso-osaka-exchanged.csv",
		"../../testdata/esso-osaka/models/esso-osaka-exchanged.csv",
	};
	pmm_model *m = NULL;
	pmm_error err = {0};
	char buf[1200];
	if (argc > 1) {
		if (pmm_model_read(argv[1], &m, &err) != PMM_OK)
			fprintf(stderr, "bench_model_eval: %s\n",
				pmm_error_format(&err, buf, sizeof buf));
		return m;
	}
	for (size_t i = 0; i < sizeof tries / sizeof tries[0] && !m; i++)
		pmm_model_read(tries[i], &m, NULL);
	if (!m)
		fprintf(stderr, "bench_model_eval: esso-osaka-exchanged.csv not found; run from the source root or give the file\n");
	return m;
}

typedef double (*kernel)(const pmm_model_compiled *c,
			 const pmm_condition *cd, const pmm_state *s,
			 size_t n);

static double run_eval(const pmm_model_compiled *c, const pmm_condition *cd,
		       const pmm_state *s, size_t n)
{
	double sink = 0, f[3];
	for (size_t i = 0; i < n; i++) {
		pmm_model_eval(c, &s[i % NSTATES], f);
		sink += f[0] + f[1] + f[2];
	}
	return sink;
}

static double run_split(const pmm_model_compiled *c, const pmm_condition *cd,
			const pmm_state *s, size_t n)
{
	double sink = 0, f[3], a[3][3];
	for (size_t i = 0; i < n; i++) {
		pmm_model_eval_split(c, &s[i % NSTATES], f, a);
		sink += f[0] + f[1] + f[2] + a[1][1];
	}
	return sink;
}

static double run_terms(const pmm_model_compiled *c, const pmm_condition *cd,
			const pmm_state *s, size_t n)
{
	double sink = 0;
	for (size_t i = 0; i < n; i++)
		for (int eq = 0; eq < PMM_EQ_COUNT; eq++)
			for (size_t k = 0; k < cd->ncoef[eq]; k++)
				sink += cd->coef[eq][k].value *
					pmm_term_value(&cd->coef[eq][k].term,
						       &s[i % NSTATES]);
	return sink;
}

static double best_rate(kernel k, const pmm_model_compiled *c,
			const pmm_condition *cd, const pmm_state *s, size_t n,
			double *sink)
{
	double best = 0;
	for (int r = 0; r < REPEATS; r++) {
		double t0 = bench_wall();
		*sink += k(c, cd, s, n);
		double dt = bench_wall() - t0;
		if (dt > 0 && n / dt > best)
			best = n / dt;
	}
	return best;
}

int main(int argc, char **argv)
{
	pmm_model *m = load(argc, argv);
	if (!m)
		return 1;
	double millions = argc > 2 ? atof(argv[2]) : 20.0;
	size_t n = (size_t)(millions * 1e6);
	size_t ci = 0;
	if (pmm_model_find(m, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-9, &ci) != PMM_OK)
		ci = 0;
	pmm_model_compiled *c = NULL;
	if (n == 0 || pmm_model_compile(m, ci, PMM_MODEL_NO_OVERLAY, &c) != PMM_OK) {
		fprintf(stderr, "bench_model_eval: cannot compile the model\n");
		pmm_model_free(m);
		return 1;
	}
	const pmm_condition *cd = pmm_model_condition(m, ci);
	static pmm_state states[NSTATES];
	fill_states(states, NSTATES);
	double sink = 0;
	double r_eval = best_rate(run_eval, c, cd, states, n, &sink);
	double r_split = best_rate(run_split, c, cd, states, n, &sink);
	double r_terms = best_rate(run_terms, c, cd, states, n / 10, &sink);
	printf("model: condition h/T %g, Fn %g; terms X %zu, Y %zu, N %zu\n",
	       cd->h_T, cd->Fn, cd->ncoef[0], cd->ncoef[1], cd->ncoef[2]);
	printf("pmm_model_eval        %8.1f million evaluations/s  (%.1f ns each; goal >= 20 million/s: %s)\n",
	       r_eval / 1e6, 1e9 / r_eval, r_eval >= 20e6 ? "met" : "NOT met");
	printf("pmm_model_eval_split  %8.1f million evaluations/s  (%.1f ns each)\n",
	       r_split / 1e6, 1e9 / r_split);
	printf("term by term          %8.1f million evaluations/s  (pmm_term_value, for comparison)\n",
	       r_terms / 1e6);
	fprintf(stderr, "(checksum %g)\n", sink);
	pmm_model_compiled_free(c);
	pmm_model_free(m);
	return 0;
}
