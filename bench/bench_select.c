/* bench_select: the all-subsets search over 20 candidate terms (2^20 - 1,
 * about 10^6 subsets) of a yawing-moment design of 200 rows, the figure
 * issue 4 asks for (goal: within 1 s on one core). The rows are random
 * mode-mix states (v, r, rudder angle, eta) seeded for repeatability, the
 * response a manoeuvring-model-like N' plus noise. Also times the PRESS
 * criterion (which works on the n-vectors, not the compressed triangle), the
 * hierarchical search and the stepwise search, for comparison. */
#include <pmm/select.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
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

static const char *const TERMS[20] = {"0",   "n",    "v",    "r",    "d",   "vn",  "rn",
				      "dn",  "v|v|", "r|r|", "d|d|", "vvr", "vrr", "vvv",
				      "rrr", "ddd",  "v|r|", "|v|r", "vnn", "dnn"};

static pmm_design *make_design(size_t n)
{
	pmm_term t[20];
	for (int j = 0; j < 20; j++)
		if (pmm_term_parse(TERMS[j], &t[j], NULL) != PMM_OK)
			return NULL;
	pmm_design *d = pmm_design_alloc(PMM_EQ_N, t, 20);
	if (!d)
		return NULL;
	d->n = d->cap = n;
	d->X = malloc(n * 20 * sizeof *d->X);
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
		for (int j = 0; j < 20; j++)
			d->X[i * 20 + j] = pmm_term_value(&t[j], &st);
		double noise = 1e-4 * sqrt(-2.0 * log(u01(&s))) * cos(2.0 * M_PI * u01(&s));
		d->y[i] = -2e-5 - 2e-5 * st.n - 1680e-5 * st.v - 348e-5 * st.r - 160e-5 * st.d +
			  135e-5 * st.v * st.n - 100e-5 * st.d * st.n + 364e-5 * st.v * fabs(st.v) -
			  316e-5 * st.r * fabs(st.r) - 3000e-5 * st.v * st.v * st.r + noise;
	}
	return d;
}

static int time_one(const pmm_design *d, const char *label, pmm_select_opts *o)
{
	pmm_select_result *r = NULL;
	pmm_error err;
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

int main(void)
{
	pmm_design *d = make_design(200);
	if (!d) {
		fprintf(stderr, "bench_select: out of memory\n");
		return 1;
	}
	printf("all subsets of %zu candidate terms, %zu rows (N equation)\n", d->p, d->n);
	pmm_select_opts o;
	pmm_select_defaults(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.intercept_col = 0;
	int bad = time_one(d, "subsets, BIC, best 3 per size", &o);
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
	return bad;
}
