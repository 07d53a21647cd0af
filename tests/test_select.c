/* Term selection (pmm/select.h), checked against the Esso Osaka paper's
 * Table 2 rebuilt synthetically: mode-A (static drift) yawing moments from
 * the paper's model 4 at h/T 1.5, N' = N'v v + N'v eta v eta + N'v|v| v|v|
 * (-1680e-5, 435e-5, 364e-5), at drift angles -20..20 deg in 2 deg steps
 * (v' = -sin beta) and eta 0.5, 1.0, 1.5, with seeded Gaussian noise of the
 * paper's STD (0.5e-4). The six-term fit (the paper's model 1) must show the
 * multicollinearity lesson: high R and F > FT, most |t| < tT, large VIFs;
 * backward elimination by t must end at model 4. Then the rules: hierarchy,
 * forced terms, option refusals, parity, the cycle guard, determinism, and
 * the all-subsets search against a brute-force search with dense refits. */
#include "check.h"
#include "regress_private.h"
#include "select_private.h"

#include <pmm/select.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- data ---- */

/* splitmix64 and Box-Muller: the same noise on every machine. */
typedef struct rng {
	uint64_t s;
} rng;

static double rng_u01(rng *g)
{
	g->s += 0x9E3779B97F4A7C15ull;
	uint64_t z = g->s;
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
	z ^= z >> 31;
	return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

static double rng_gauss(rng *g)
{
	double a = rng_u01(g), b = rng_u01(g);
	return sqrt(-2.0 * log(a)) * cos(2.0 * M_PI * b);
}

/* A design for equation eq with the given terms, rows unset. */
static pmm_design *make_design(int eq, const char *const *names, size_t p, size_t n)
{
	pmm_term t[32];
	for (size_t j = 0; j < p; j++)
		if (pmm_term_parse(names[j], &t[j], NULL) != PMM_OK)
			return NULL;
	pmm_design *d = pmm_design_new(eq, t, p);
	if (!d)
		return NULL;
	d->n = d->cap = n;
	d->X = calloc(n * p, sizeof *d->X);
	d->y = calloc(n, sizeof *d->y);
	return d;
}

static const double ETA[3] = {0.5, 1.0, 1.5};
#define NBETA 21 /* -20..20 deg, 2 deg steps */
#define NMODEA (3 * NBETA)

/* Mode-A rows: terms at (v, eta), N' of model 4 plus noise of SD sigma,
 * plus an asymmetry N'0 + N'eta eta when asym is nonzero. */
static pmm_design *mode_a(const char *const *names, size_t p, double sigma, uint64_t seed,
			  double asym)
{
	pmm_design *d = make_design(PMM_EQ_N, names, p, NMODEA);
	if (!d)
		return NULL;
	rng g = {seed};
	size_t i = 0;
	for (int e = 0; e < 3; e++)
		for (int b = 0; b < NBETA; b++, i++) {
			pmm_state s = {0};
			s.v = -sin((-20.0 + 2.0 * b) * M_PI / 180.0);
			s.n = ETA[e];
			for (size_t j = 0; j < p; j++)
				d->X[i * p + j] = pmm_term_value(&d->term[j], &s);
			d->y[i] = -1680e-5 * s.v + 435e-5 * s.v * s.n + 364e-5 * s.v * fabs(s.v) +
				  asym * (-2e-5 - 2e-5 * s.n) + sigma * rng_gauss(&g);
		}
	return d;
}

static const char *const SIX[6] = {"v", "vn", "v|v|", "v|v|n", "vnn", "vvv"};
#define SIGMA 0.5e-4
#define SEED 2

/* ---- helpers ---- */

static const pmm_select_step *chosen(const pmm_select_result *r)
{
	return &r->step[r->chosen];
}

/* 1 if the model is exactly the named columns. */
static int model_is(const pmm_design *d, const unsigned char *in, const char *const *names,
		    size_t k)
{
	size_t count = 0;
	for (size_t j = 0; j < d->p; j++) {
		int want = 0;
		for (size_t l = 0; l < k; l++)
			want |= strcmp(d->name[j], names[l]) == 0;
		if ((in[j] != 0) != want)
			return 0;
		count += want;
	}
	return count == k;
}

static int column(const pmm_design *d, const char *name)
{
	for (size_t j = 0; j < d->p; j++)
		if (strcmp(d->name[j], name) == 0)
			return (int)j;
	return -1;
}

static pmm_select_result *run(const pmm_design *d, const pmm_select_opts *o, int expect)
{
	pmm_select_result *r = NULL;
	pmm_error err = {0};
	pmm_error_clear(&err);
	int status = pmm_select(d, o, &r, &err);
	CHECK(status == expect, "pmm_select: %d (%s), expected %d", status, err.text, expect);
	return r;
}

static void print_fit(const char *label, const pmm_regress_result *f)
{
	printf("%s: R = %.5f, F = %.1f, FT = %.2f, tT = %.3f, STD = %.3g\n", label, f->r, f->f,
	       f->f_crit, f->t_crit, f->s);
	for (size_t c = 0; c < f->ncol; c++)
		printf("  N'%-6s %9.1f e-5  t = %7.2f  VIF = %7.1f\n", f->coef[c].name,
		       f->coef[c].value * 1e5, f->coef[c].t, f->coef[c].vif);
}

/* ---- Table 2: model 1 and the elimination to model 4 ---- */

static void test_table2_model1(void)
{
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_NONE;
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (r) {
		const pmm_regress_result *f = r->step[0].fit;
		print_fit("Table 2 model 1 (six terms)", f);
		int small = 0;
		double vif_max = 0.0;
		for (size_t c = 0; c < f->ncol; c++) {
			small += fabs(f->coef[c].t) < f->t_crit;
			vif_max = fmax(vif_max, f->coef[c].vif);
		}
		CHECK(f->r > 0.99, "R = %g", f->r);
		CHECK(f->f > f->f_crit, "F = %g, FT = %g", f->f, f->f_crit);
		CHECK(small >= 4, "%d of 6 |t| below tT", small);
		CHECK(vif_max > 100.0, "largest VIF %g", vif_max);
		CHECK(f->convention == PMM_REGRESS_UNCENTRED, "no intercept: uncentred");
		CHECK_NEAR(f->s, SIGMA, 0.2 * SIGMA);
	}
	pmm_select_result_free(r);
	pmm_design_free(d);
}

static void test_table2_backward(void)
{
	static const char *const model4[3] = {"v", "vn", "v|v|"};
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (!r)
		goto out;
	const pmm_select_step *s = chosen(r);
	CHECK(r->chosen == r->nstep - 1, "backward chooses its last model");
	CHECK(model_is(d, s->in, model4, 3), "backward ends at model 4 {v, vn, v|v|}");
	print_fit("Table 2 model 4 (backward by t)", s->fit);
	for (size_t c = 0; c < s->fit->ncol; c++)
		CHECK(fabs(s->fit->coef[c].t) > s->fit->t_crit, "%s |t| = %g", s->fit->coef[c].name,
		      s->fit->coef[c].t);
	CHECK_NEAR(s->fit->coef[0].value, -1680e-5, 30e-5);
	CHECK_NEAR(s->fit->coef[1].value, 435e-5, 30e-5);
	CHECK_NEAR(s->fit->coef[2].value, 364e-5, 60e-5);
	for (size_t i = 1; i < r->nstep; i++) { /* each step dropped the smallest |t| */
		const pmm_select_step *prev = &r->step[i - 1], *cur = &r->step[i];
		const pmm_regress_result *f = prev->fit;
		double tmin = INFINITY;
		for (size_t c = 0; c < f->ncol; c++)
			tmin = fmin(tmin, fabs(f->coef[c].t));
		int j = cur->changed;
		CHECK(j >= 0 && !cur->added && prev->in[j] && !cur->in[j], "step %zu removes", i);
		CHECK_REL(cur->stat, tmin, 1e-12);
		CHECK(cur->stat < f->t_crit, "removed with |t| %g < tT %g", cur->stat, f->t_crit);
		CHECK(strstr(cur->why, "removed ") && strstr(cur->why, d->name[j]) &&
		      strstr(cur->why, "< tT ="), "why: %s", cur->why);
		printf("  step %zu: %s\n", i, cur->why);
	}
	printf("  chosen: %s\n", r->why);
out:
	pmm_select_result_free(r);
	pmm_design_free(d);
}

static void test_table2_other_methods(void)
{
	static const char *const model4[3] = {"v", "vn", "v|v|"};
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	const pmm_select_method m[3] = {PMM_SELECT_FORWARD, PMM_SELECT_STEPWISE,
					PMM_SELECT_SUBSETS};
	for (int i = 0; i < 3; i++) {
		o.method = m[i];
		pmm_select_result *r = run(d, &o, PMM_OK);
		if (!r)
			continue;
		CHECK(model_is(d, chosen(r)->in, model4, 3), "method %d finds model 4 (%s)",
		      (int)m[i], r->why);
		if (m[i] == PMM_SELECT_STEPWISE) {
			CHECK(r->step[0].k == 0 && r->step[0].fit->ncol == 0,
			      "stepwise starts from the empty model");
			CHECK(strstr(r->step[0].why, "empty model"), "%s", r->step[0].why);
			for (size_t s = 0; s < r->nstep; s++)
				printf("  stepwise %zu: %s\n", s, r->step[s].why);
			printf("  stepwise: %s\n", r->why);
			for (size_t s = 1; s < r->nstep; s++)
				CHECK(r->step[s].added ? r->step[s].p_value < o.p_enter
						       : r->step[s].p_value > o.p_remove,
				      "step %zu: %s", s, r->step[s].why);
		}
		if (m[i] == PMM_SELECT_SUBSETS) {
			CHECK(isfinite(chosen(r)->criterion), "BIC of the chosen model");
			CHECK_REL(chosen(r)->criterion, chosen(r)->fit->bic, 1e-12);
			for (size_t s = 0; s < r->nstep; s++)
				CHECK(r->step[s].criterion >= chosen(r)->criterion, "BIC minimal");
			printf("  subsets: %s\n", r->why);
			/* branch and bound: at most the 2^6 - 1 subsets */
			CHECK(r->n_evaluated > 0 && r->n_evaluated <= 63, "%zu of 2^6 - 1 subsets",
			      r->n_evaluated);
		}
		pmm_select_result_free(r);
	}
	pmm_design_free(d);
}

/* ---- hierarchy ---- */

/* N' = N'v eta v eta only (no N'v): without hierarchy the searches keep vn
 * alone; with it, v must stay (backward) or enter first (forward), because
 * v is vn's parent. */
static void test_hierarchy(void)
{
	static const char *const names[2] = {"v", "vn"};
	pmm_design *d = make_design(PMM_EQ_N, names, 2, NMODEA);
	rng g = {7};
	for (size_t i = 0; i < NMODEA; i++) {
		double v = -sin((-20.0 + 2.0 * (double)(i % NBETA)) * M_PI / 180.0);
		double n = ETA[i / NBETA];
		d->X[2 * i] = v;
		d->X[2 * i + 1] = v * n;
		d->y[i] = 435e-5 * v * n + SIGMA * rng_gauss(&g);
	}
	static const char *const vn[1] = {"vn"};
	pmm_select_opts o;
	pmm_select_default(&o);
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (r)
		CHECK(model_is(d, chosen(r)->in, vn, 1), "backward without hierarchy: {vn}");
	pmm_select_result_free(r);
	o.hierarchy = 1;
	r = run(d, &o, PMM_OK);
	if (r) {
		CHECK(model_is(d, chosen(r)->in, names, 2), "backward with hierarchy keeps v");
		printf("hierarchical backward: %s\n", r->why);
		CHECK(r->nstep == 1 && strstr(r->why, "v (|t| =") && strstr(r->why, "parent"),
		      "%s", r->why);
		const pmm_regress_coef *cv = &chosen(r)->fit->coef[0];
		CHECK(fabs(cv->t) < chosen(r)->fit->t_crit, "v insignificant, kept: t = %g", cv->t);
	}
	pmm_select_result_free(r);
	o.method = PMM_SELECT_FORWARD;
	o.hierarchy = 0;
	r = run(d, &o, PMM_OK);
	if (r)
		CHECK(r->nstep >= 2 && r->step[1].changed == 1, "forward: vn enters first");
	pmm_select_result_free(r);
	o.hierarchy = 1;
	r = run(d, &o, PMM_OK);
	if (r)
		CHECK(r->nstep >= 2 && r->step[1].changed == 0, "hierarchical forward: v first");
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* Every kept model of a hierarchical search over the six terms holds the
 * parents of its terms: v|v|n needs v|v| and vn, vnn needs vn, v|v| and vn
 * need v (and vvv's parent vv is not admissible in N, so it needs none). */
static void test_hierarchy_parents(void)
{
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.hierarchy = 1;
	o.best_per_size = 10;
	pmm_select_result *r = run(d, &o, PMM_OK);
	int v = column(d, "v"), vn = column(d, "vn"), vav = column(d, "v|v|"),
	    vavn = column(d, "v|v|n"), vnn = column(d, "vnn"), vvv = column(d, "vvv");
	int saw_vvv_alone = 0;
	for (size_t s = 0; r && s < r->nstep; s++) {
		const unsigned char *in = r->step[s].in;
		CHECK(!in[vavn] || (in[vav] && in[vn]), "v|v|n without a parent, step %zu", s);
		CHECK(!in[vnn] || in[vn], "vnn without vn");
		CHECK(!(in[vav] || in[vn]) || in[v], "v|v| or vn without v");
		saw_vvv_alone |= r->step[s].k == 1 && in[vvv];
	}
	printf("hierarchical subsets of the six terms: %zu of 63\n", r ? r->n_evaluated : 0);
	CHECK(saw_vvv_alone, "vvv has no admissible parent, so it may stand alone");
	/* 1 + 1 + 2 + ... : the hierarchical subsets are far fewer than 63 */
	CHECK(r && r->n_evaluated < 63, "hierarchy prunes: %zu", r ? r->n_evaluated : 0);
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* ---- forced terms, refusals, parity ---- */

static void test_forced(void)
{
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	unsigned char fin[6] = {0}, fout[6] = {0};
	int vvv = column(d, "vvv"), vav = column(d, "v|v|");
	fin[vvv] = 1;
	fout[vav] = 1;
	pmm_select_opts o;
	pmm_select_default(&o);
	o.force_in = fin;
	o.force_out = fout;
	const pmm_select_method m[4] = {PMM_SELECT_BACKWARD, PMM_SELECT_FORWARD,
					PMM_SELECT_STEPWISE, PMM_SELECT_SUBSETS};
	for (int i = 0; i < 4; i++) {
		o.method = m[i];
		pmm_select_result *r = run(d, &o, PMM_OK);
		for (size_t s = 0; r && s < r->nstep; s++)
			CHECK(r->step[s].in[vvv] && !r->step[s].in[vav],
			      "method %d step %zu: vvv forced in, v|v| forced out", (int)m[i], s);
		pmm_select_result_free(r);
	}
	fout[vvv] = 1;
	o.method = PMM_SELECT_BACKWARD;
	pmm_select_result *r = (pmm_select_result *)1;
	pmm_error err = {0};
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EINVAL && !r, "forced both in and out");
	CHECK(strstr(err.text, "vvv"), "%s", err.text);
	pmm_design_free(d);
}

static void test_refusals(void)
{
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	pmm_select_result *r = NULL;
	pmm_error err = {0};
	o.method = PMM_SELECT_STEPWISE;
	o.p_enter = 0.10;
	o.p_remove = 0.05;
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EINVAL && !r, "p_remove < p_enter refused");
	CHECK(strstr(err.text, "p_remove"), "%s", err.text);
	pmm_select_default(&o);
	o.alpha = 1.5;
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EINVAL, "alpha out of range");
	pmm_select_default(&o);
	o.intercept_col = 6;
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EINVAL, "intercept column out of range");
	CHECK(pmm_select(NULL, &o, &r, &err) == PMM_EINVAL, "NULL design");
	CHECK(pmm_select(d, &o, NULL, &err) == PMM_EINVAL, "NULL result");
	pmm_select_default(&o);
	unsigned char all[6] = {1, 1, 1, 1, 1, 1};
	o.force_out = all;
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EDATA, "everything forced out");
	d->n = 6; /* too few rows for six candidates */
	pmm_select_default(&o);
	o.eta_tol = -1; /* (these rows are at one eta: the eta rule would fold three first) */
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EDATA && strstr(err.text, "rows"), "%s",
	      err.text);
	pmm_select_result_free(NULL);
	pmm_design_free(d);
}

/* vv is even in v: it cannot appear in N. */
static void test_parity(void)
{
	static const char *const names[3] = {"v", "vv", "v|v|"};
	pmm_design *d = make_design(PMM_EQ_N, names, 3, 30);
	for (size_t i = 0; i < 30; i++) {
		double v = 0.01 * ((double)i - 14.5);
		d->X[3 * i] = v;
		d->X[3 * i + 1] = v * v;
		d->X[3 * i + 2] = v * fabs(v);
		d->y[i] = -0.017 * v + 1e-5 * sin((double)i);
	}
	pmm_select_opts o;
	pmm_select_default(&o);
	pmm_select_result *r = NULL;
	pmm_error err = {0};
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EDATA && !r, "parity-breaking vv refused");
	CHECK(strstr(err.text, "vv") && strstr(err.text, "parity"), "%s", err.text);
	o.parity = 0;
	r = run(d, &o, PMM_OK);
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* ---- aliased candidates, the empty model ---- */

static void test_aliased(void)
{
	/* a column that repeats another (d, where the rudder angle is read as
	 * the drift's v): aliased, dropped and said so (vn = v is the eta rule's,
	 * below) */
	static const char *const names[3] = {"v", "d", "v|v|"};
	pmm_design *d = make_design(PMM_EQ_N, names, 3, NBETA);
	rng g = {3};
	for (size_t i = 0; i < NBETA; i++) {
		double v = -sin((-20.0 + 2.0 * (double)i) * M_PI / 180.0);
		d->X[3 * i] = d->X[3 * i + 1] = v;
		d->X[3 * i + 2] = v * fabs(v);
		d->y[i] = -1245e-5 * v + 364e-5 * v * fabs(v) + SIGMA * rng_gauss(&g);
	}
	pmm_select_opts o;
	pmm_select_default(&o);
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (r) {
		CHECK(strstr(r->step[0].why, "aliased, dropped: "), "%s", r->step[0].why);
		CHECK(r->step[0].k == 2, "two estimable candidates start");
		CHECK(chosen(r)->fit->status == PMM_OK, "full-rank fits");
	}
	pmm_select_result_free(r);
	o.method = PMM_SELECT_NONE;
	r = run(d, &o, PMM_ESINGULAR);
	CHECK(r && r->nstep == 1 && r->step[0].fit->n_aliased == 1, "NONE: singular fit returned");
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* ---- eta-children of constant eta ---- */

/* Y on 0 n v d vn dn vnn: 11 drift rows (beta -20..20 deg in 4 deg steps, no
 * rudder) at eta_drift[i] and 21 rudder rows (delta -35..35 deg, 7 angles,
 * no drift) at eta 0.5, 1, 1.5; the truth includes a Y'v eta, which drift
 * rows at one eta cannot tell from Y'v. One run per row. */
#define NDRIFT 11
#define NRUDDER 21
static const char *const ETA_NAMES[7] = {"0", "n", "v", "d", "vn", "dn", "vnn"};

static pmm_design *drift_and_rudder(const double *eta_drift, const char *const *names, size_t p, uint64_t seed)
{
	pmm_design *d = make_design(PMM_EQ_Y, names, p, NDRIFT + NRUDDER);
	if (!d)
		return NULL;
	d->row = calloc(d->n, sizeof *d->row);
	rng g = {seed};
	for (size_t i = 0; i < d->n; i++) {
		pmm_state s = {0};
		if (i < NDRIFT) {
			s.v = -sin((-20.0 + 4.0 * (double)i) * M_PI / 180.0);
			s.n = eta_drift[i];
		} else {
			s.d = (-35.0 + 35.0 / 3.0 * (double)((i - NDRIFT) % 7)) * M_PI / 180.0;
			s.n = ETA[(i - NDRIFT) / 7];
		}
		for (size_t j = 0; j < p; j++)
			d->X[i * p + j] = pmm_term_value(&d->term[j], &s);
		d->y[i] = 4e-5 + 4e-5 * s.n - 3274e-5 * s.v - 294e-5 * s.v * s.n + 328e-5 * s.d +
			  210e-5 * s.d * s.n + SIGMA * rng_gauss(&g);
		d->row[i].run = (int)i;
	}
	return d;
}

static const pmm_regress_coef *chosen_coef(const pmm_select_result *r, const pmm_design *d, const char *name)
{
	int j = column(d, name);
	const pmm_select_step *s = chosen(r);
	if (j < 0 || !s->in[j])
		return NULL;
	return &s->fit->coef[pmm_select_coef_index_(s->in, (size_t)j)];
}

static void test_eta_children(void)
{
	double one[NDRIFT], three[NDRIFT], scatter[NDRIFT];
	rng g = {29};
	for (int i = 0; i < NDRIFT; i++) {
		one[i] = 1.0;
		three[i] = ETA[i % 3];
		scatter[i] = 1.0 + 0.003 * rng_gauss(&g);
	}
	pmm_select_opts o;
	pmm_select_default(&o);
	o.intercept_col = 0;

	/* every drift row at eta = 1: vn and vnn go into v, dn and n stay */
	pmm_design *d = drift_and_rudder(one, ETA_NAMES, 7, 5);
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (r) {
		CHECK(r->n_eta_alias == 2, "%zu folded", r->n_eta_alias);
		for (size_t a = 0; a < r->n_eta_alias && a < 2; a++) {
			const pmm_select_eta_alias *e = &r->eta_alias[a];
			CHECK(e->parent == 2 && e->child == (a ? 6u : 4u) && e->k == (int)a + 1 && e->factor == 1.0 &&
				      e->spread == 0.0 && e->nruns == 10,
			      "fold %zu: %zu into %zu, k %d, factor %g, spread %g, %zu runs", a, e->child, e->parent,
			      e->k, e->factor, e->spread, e->nruns);
		}
		CHECK(strstr(r->step[0].why, "; eta constant: v includes vn, v includes vnn"), "%s", r->step[0].why);
		char text[400];
		pmm_select_eta_alias_text(&r->eta_alias[0], PMM_EQ_Y, PMM_TERM_TEXT, text, sizeof text);
		CHECK(!strcmp(text, "Y'v eta not determined: eta = 1 in the 10 runs that determine Y'v; Y'v includes it"),
		      "%s", text);
		pmm_select_eta_alias_text(&r->eta_alias[1], PMM_EQ_Y, PMM_TERM_CANON, text, sizeof text);
		CHECK(!strcmp(text, "vnn not determined: eta^2 = 1 in the 10 runs that determine v; v includes it"),
		      "%s", text);
		/* the model file's note on v, and back */
		pmm_select_eta_note(r, 2, text, sizeof text);
		CHECK(!strcmp(text, "includes vn: eta = 1 in the 10 runs that determine v; "
				    "includes vnn: eta^2 = 1 in the 10 runs that determine v"), "%s", text);
		pmm_select_eta_alias e;
		pmm_term vnn;
		pmm_term_parse("vnn", &vnn, NULL);
		CHECK(pmm_select_eta_note_parse(text, 1, &e) == PMM_OK && pmm_term_equal(&e.child_term, &vnn) &&
			      e.k == 2 && e.factor == 1.0 && e.nruns == 10 && e.spread == 0.0,
		      "note entry 1 read back");
		CHECK(pmm_select_eta_note_parse(text, 2, &e) == PMM_ENOTFOUND, "no entry 2");
		CHECK(pmm_select_eta_note_parse("hydrodynamic part only", 0, &e) == PMM_ENOTFOUND, "another note");
		pmm_select_eta_note(r, 3, text, sizeof text);
		CHECK(text[0] == '\0', "d includes nothing: %s", text);
		/* Y'v is the fit without vn and vnn: the same numbers */
		static const char *const by_hand[5] = {"0", "n", "v", "d", "dn"};
		pmm_design *h = drift_and_rudder(one, by_hand, 5, 5);
		pmm_select_result *rh = run(h, &o, PMM_OK);
		const pmm_regress_coef *cv = chosen_coef(r, d, "v"), *hv = rh ? chosen_coef(rh, h, "v") : NULL;
		CHECK(cv && hv && cv->value == hv->value && cv->se == hv->se, "Y'v %.17g vs by hand %.17g",
		      cv ? cv->value : NAN, hv ? hv->value : NAN);
		/* and it is Y'v + Y'v eta of the truth (eta = 1), within 4 SE */
		CHECK(cv && fabs(cv->value - (-3274e-5 - 294e-5)) < 4 * cv->se, "Y'v %g +- %g", cv ? cv->value : NAN,
		      cv ? cv->se : NAN);
		CHECK(r->step[0].in[1] && r->step[0].in[5] && r->step[0].k == 5, "dn and n stay candidates");
		pmm_select_result_free(rh);
		pmm_design_free(h);
	}
	pmm_select_result_free(r);
	/* with no selection too */
	o.method = PMM_SELECT_NONE;
	r = run(d, &o, PMM_OK);
	if (r)
		CHECK(r->n_eta_alias == 2 && r->step[0].k == 5 && strstr(r->step[0].why, "eta constant"), "%s",
		      r->step[0].why);
	pmm_select_result_free(r);
	o.method = PMM_SELECT_BACKWARD;
	/* the rule off: the pivoted QR drops one of each aliased set, as before */
	o.eta_tol = -1;
	r = run(d, &o, PMM_OK);
	if (r)
		CHECK(r->n_eta_alias == 0 && strstr(r->step[0].why, "aliased, dropped"), "%s", r->step[0].why);
	pmm_select_result_free(r);
	o.eta_tol = 0;
	/* a parent forced out: vnn goes into vn, which stays */
	unsigned char fout[7] = {0, 0, 1, 0, 0, 0, 0};
	o.force_out = fout;
	r = run(d, &o, PMM_OK);
	if (r)
		CHECK(r->n_eta_alias == 1 && r->eta_alias[0].child == 6 && r->eta_alias[0].parent == 4 &&
			      r->eta_alias[0].k == 1,
		      "%s", r->step[0].why);
	pmm_select_result_free(r);
	o.force_out = NULL;
	/* a forced-in child that would fold is refused, and the message says why */
	unsigned char fin[7] = {0, 0, 0, 0, 1, 0, 0};
	o.force_in = fin;
	pmm_error err = {0};
	r = NULL;
	CHECK(pmm_select(d, &o, &r, &err) == PMM_EDATA && !r, "forced-in vn refused");
	CHECK(strstr(err.text, "forced-in term vn: vn not determined: eta = 1 in the 10 runs that determine v; "
			       "v includes it (force v in instead)"), "%s", err.text);
	o.force_in = NULL;
	/* a table design is columns, not terms: no rule */
	d->named = 1;
	r = run(d, &o, PMM_OK);
	CHECK(r && r->n_eta_alias == 0, "a table design folds nothing");
	pmm_select_result_free(r);
	pmm_design_free(d);

	/* eta at three settings in the drift rows: everything stays */
	d = drift_and_rudder(three, ETA_NAMES, 7, 5);
	r = run(d, &o, PMM_OK);
	CHECK(r && r->n_eta_alias == 0 && !strstr(r->step[0].why, "eta constant") && r->step[0].k == 7,
	      "eta varies: %s", r ? r->step[0].why : "");
	if (r)
		CHECK(chosen_coef(r, d, "vn") != NULL, "Y'v eta selected where eta varies");
	pmm_select_result_free(r);
	pmm_design_free(d);

	/* eta = 1 with 0.3 % scatter: within the default 1 %, not within 0.1 % */
	d = drift_and_rudder(scatter, ETA_NAMES, 7, 5);
	r = run(d, &o, PMM_OK);
	if (r) {
		CHECK(r->n_eta_alias == 2 && r->eta_alias[0].spread > 1e-3 && r->eta_alias[0].spread < 6e-3 &&
			      fabs(r->eta_alias[0].factor - 1.0) < 3e-3,
		      "scatter: %zu folded, spread %g, factor %g", r->n_eta_alias,
		      r->n_eta_alias ? r->eta_alias[0].spread : NAN, r->n_eta_alias ? r->eta_alias[0].factor : NAN);
		char text[400];
		pmm_select_eta_note(r, 2, text, sizeof text);
		pmm_select_eta_alias e;
		CHECK(strstr(text, " (RMS variation ") && pmm_select_eta_note_parse(text, 0, &e) == PMM_OK &&
			      fabs(e.spread - r->eta_alias[0].spread) < 0.05 * r->eta_alias[0].spread,
		      "%s", text);
	}
	pmm_select_result_free(r);
	o.eta_tol = 1e-3;
	r = run(d, &o, PMM_OK);
	CHECK(r && r->n_eta_alias == 0, "scatter beyond 0.1 %%");
	pmm_select_result_free(r);
	o.eta_tol = 0;
	pmm_design_free(d);

	/* the constant and its children: X on 0 n nn vv at eta = 0.8 in every row */
	static const char *const xnames[4] = {"0", "n", "nn", "vv"};
	d = make_design(PMM_EQ_X, xnames, 4, NDRIFT);
	for (size_t i = 0; d && i < NDRIFT; i++) {
		pmm_state s = {0};
		s.v = -sin((-20.0 + 4.0 * (double)i) * M_PI / 180.0);
		s.n = 0.8;
		for (size_t j = 0; j < 4; j++)
			d->X[i * 4 + j] = pmm_term_value(&d->term[j], &s);
		d->y[i] = -136e-5 + 158e-5 * 0.64 - 22e-5 * 0.8 + 300e-5 * s.v * s.v + SIGMA * rng_gauss(&g);
	}
	r = run(d, &o, PMM_OK);
	if (r) {
		CHECK(r->n_eta_alias == 2 && r->eta_alias[0].child == 1 && r->eta_alias[0].parent == 0 &&
			      r->eta_alias[1].child == 2 && r->eta_alias[1].parent == 0 && r->eta_alias[1].k == 2,
		      "%s", r->step[0].why);
		CHECK(r->n_eta_alias == 2 && fabs(r->eta_alias[0].factor - 0.8) < 1e-15 &&
			      fabs(r->eta_alias[1].factor - 0.64) < 1e-15 && r->eta_alias[0].nruns == NDRIFT,
		      "factors %g %g", r->eta_alias[0].factor, r->eta_alias[1].factor);
		const pmm_regress_coef *c0 = chosen_coef(r, d, "0");
		CHECK(c0 && fabs(c0->value - (-136e-5 + 158e-5 * 0.64 - 22e-5 * 0.8)) < 4 * c0->se, "X'0 %g",
		      c0 ? c0->value : NAN);
	}
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* ---- the cycle guard ---- */

/* Two nearly collinear terms (v and vn with eta close to 1) and a response
 * built so that in the two-term model both have |t| = 1.9 exactly (p = 0.073
 * on 18 df). With p_remove 0.05 < p_enter 0.10 (which pmm_select refuses)
 * the term that just entered is at once removable and re-enterable: the
 * search would cycle {v} -> {v, vn} -> {v} -> ... The internal entry
 * point skips the refusal, so the guard is seen to stop the search at the
 * first revisit. With p_enter <= p_remove no cycle is possible (see
 * docs/selection.md). */
static void test_cycle_guard(void)
{
	static const char *const names[2] = {"v", "vn"};
	const size_t n = 20;
	pmm_design *d = make_design(PMM_EQ_N, names, 2, n);
	rng g = {11};
	double e[20], a11 = 0, a12 = 0, a22 = 0;
	for (size_t i = 0; i < n; i++) {
		double v = 0.02 * ((double)i - 9.5), eta = 1.0 + 0.05 * rng_gauss(&g);
		d->X[2 * i] = v;
		d->X[2 * i + 1] = v * eta;
		e[i] = rng_gauss(&g);
		a11 += v * v;
		a12 += v * v * eta;
		a22 += v * eta * v * eta;
	}
	/* e orthogonal to both columns (Gram-Schmidt), then unit norm */
	for (int c = 0; c < 2; c++) {
		double q[20], qq = 0, qe = 0;
		for (size_t i = 0; i < n; i++)
			q[i] = d->X[2 * i + c];
		if (c == 1) {
			double p = 0, vv = 0;
			for (size_t i = 0; i < n; i++) {
				p += q[i] * d->X[2 * i];
				vv += d->X[2 * i] * d->X[2 * i];
			}
			for (size_t i = 0; i < n; i++)
				q[i] -= p / vv * d->X[2 * i];
		}
		for (size_t i = 0; i < n; i++) {
			qq += q[i] * q[i];
			qe += q[i] * e[i];
		}
		for (size_t i = 0; i < n; i++)
			e[i] -= qe / qq * q[i];
	}
	double ee = 0;
	for (size_t i = 0; i < n; i++)
		ee += e[i] * e[i];
	double s = 1.0 / sqrt((double)(n - 2)), det = a11 * a22 - a12 * a12;
	double b1 = 1.9 * s * sqrt(a22 / det), b2 = 1.9 * s * sqrt(a11 / det);
	for (size_t i = 0; i < n; i++)
		d->y[i] = b1 * d->X[2 * i] + b2 * d->X[2 * i + 1] + e[i] / sqrt(ee);

	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_STEPWISE;
	o.p_enter = 0.10;
	o.p_remove = 0.05;
	pmm_select_result *r = NULL;
	pmm_error err = {0};
	CHECK(pmm_select_run_(d, &o, &r, &err) == PMM_OK, "%s", err.text);
	if (r) {
		printf("cycle guard: %s\n", r->why);
		CHECK(strstr(r->why, "a cycle"), "the guard stops the cycle: %s", r->why);
		CHECK(r->nstep <= 4, "%zu steps", r->nstep);
		for (size_t i = 0; i < r->nstep; i++) /* no model twice on the path */
			for (size_t j = 0; j < i; j++)
				CHECK(memcmp(r->step[i].in, r->step[j].in, 2) != 0, "revisit");
	}
	pmm_select_result_free(r);
	o.p_remove = 0.10; /* the legal settings: enters, stays */
	r = run(d, &o, PMM_OK);
	if (r)
		CHECK(chosen(r)->k == 2 && !strstr(r->why, "cycle"), "%s", r->why);
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* ---- determinism ---- */

static int same_result(const pmm_select_result *a, const pmm_select_result *b)
{
	if (a->nstep != b->nstep || a->chosen != b->chosen || strcmp(a->why, b->why))
		return 0;
	for (size_t s = 0; s < a->nstep; s++) {
		const pmm_select_step *x = &a->step[s], *y = &b->step[s];
		if (memcmp(x->in, y->in, a->p) || strcmp(x->why, y->why) ||
		    x->fit->ncol != y->fit->ncol || x->fit->rss != y->fit->rss)
			return 0;
		for (size_t c = 0; c < x->fit->ncol; c++)
			if (x->fit->coef[c].value != y->fit->coef[c].value)
				return 0;
	}
	return 1;
}

static void test_determinism(void)
{
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	const pmm_select_method m[4] = {PMM_SELECT_BACKWARD, PMM_SELECT_FORWARD,
					PMM_SELECT_STEPWISE, PMM_SELECT_SUBSETS};
	for (int i = 0; i < 4; i++) {
		o.method = m[i];
		pmm_select_result *a = run(d, &o, PMM_OK), *b = run(d, &o, PMM_OK);
		CHECK(a && b && same_result(a, b), "method %d: same path twice", (int)m[i]);
		pmm_select_result_free(a);
		pmm_select_result_free(b);
	}
	pmm_design_free(d);
}

/* max_steps bounds the moves; max_size the subsets; Cp is SSE/s^2_full -
 * n + 2p with s^2 of the full candidate model. */
static void test_bounds_and_cp(void)
{
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	o.max_steps = 1;
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (r)
		CHECK(r->nstep == 2 && strstr(r->why, "max_steps"), "%zu: %s", r->nstep, r->why);
	pmm_select_result_free(r);
	pmm_select_default(&o);
	o.method = PMM_SELECT_NONE;
	r = run(d, &o, PMM_OK);
	double s2 = r ? r->step[0].fit->s * r->step[0].fit->s : NAN;
	pmm_select_result_free(r);
	o.method = PMM_SELECT_SUBSETS;
	o.criterion = PMM_CRIT_CP;
	o.max_size = 2;
	r = run(d, &o, PMM_OK);
	for (size_t i = 0; r && i < r->nstep; i++) {
		const pmm_select_step *st = &r->step[i];
		CHECK(st->k <= 2, "max_size 2: %zu", st->k);
		CHECK_REL(st->criterion, st->fit->rss / s2 - (double)d->n + 2.0 * (double)st->k,
			  1e-9);
	}
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* ---- all subsets against brute force ---- */

#define NBIG 12
#define KEEP 3

typedef struct best {
	double score[NBIG + 1][KEEP];
	unsigned mask[NBIG + 1][KEEP];
	int n[NBIG + 1];
} best;

static void best_insert(best *b, int k, double score, unsigned mask)
{
	int nk = b->n[k];
	if (nk == KEEP && !(score < b->score[k][KEEP - 1]))
		return;
	int at = nk < KEEP ? nk : KEEP - 1;
	if (nk < KEEP)
		b->n[k]++;
	while (at > 0 && score < b->score[k][at - 1]) {
		b->score[k][at] = b->score[k][at - 1];
		b->mask[k][at] = b->mask[k][at - 1];
		at--;
	}
	b->score[k][at] = score;
	b->mask[k][at] = mask;
}

/* Hierarchy of a mask, checked by the term algebra directly. */
static int hierarchical(const pmm_design *d, unsigned mask)
{
	for (size_t j = 0; j < d->p; j++) {
		if (!(mask >> j & 1) || pmm_term_degree(&d->term[j]) < 2)
			continue;
		for (int f = 0; f < PMM_F_COUNT; f++) {
			if (!d->term[j].e[f])
				continue;
			pmm_term q = d->term[j];
			q.e[f]--;
			for (size_t l = 0; l < d->p; l++)
				if (pmm_term_equal(&d->term[l], &q) &&
				    pmm_term_admissible(&q, d->eq) && !(mask >> l & 1))
					return 0;
		}
	}
	return 1;
}

/* Every subset refitted by pmm_regress_dense: the reference. */
static void brute_force(const pmm_design *d, int icol, int press, int hier, best *b)
{
	memset(b, 0, sizeof *b);
	double *xs = malloc(d->n * NBIG * sizeof *xs);
	const char *names[NBIG];
	for (unsigned mask = 1; mask < 1u << NBIG; mask++) {
		if (hier && !hierarchical(d, mask))
			continue;
		size_t k = 0, cols[NBIG];
		pmm_regress_input in = {0};
		for (size_t j = 0; j < NBIG; j++)
			if (mask >> j & 1) {
				if ((int)j == icol) {
					in.has_intercept = 1;
					in.intercept_col = k;
				}
				names[k] = d->name[j];
				cols[k++] = j;
			}
		for (size_t i = 0; i < d->n; i++)
			for (size_t l = 0; l < k; l++)
				xs[i * k + l] = d->X[i * NBIG + cols[l]];
		in.n = d->n;
		in.p = k;
		in.X = xs;
		in.y = d->y;
		in.names = names;
		pmm_regress_result *f = NULL;
		int status = pmm_regress_dense(&in, &f, NULL);
		if (status == PMM_OK)
			best_insert(b, (int)k, press ? f->press : f->rss, mask);
		pmm_regress_result_free(f);
	}
	free(xs);
}

static unsigned mask_of(const unsigned char *in, size_t p)
{
	unsigned m = 0;
	for (size_t j = 0; j < p; j++)
		m |= (unsigned)(in[j] != 0) << j;
	return m;
}

static void compare_subsets(const pmm_design *d, int icol, pmm_select_criterion crit, int hier)
{
	best b;
	brute_force(d, icol, crit == PMM_CRIT_PRESS, hier, &b);
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.criterion = crit;
	o.intercept_col = icol;
	o.hierarchy = hier;
	o.best_per_size = KEEP;
	pmm_select_result *r = run(d, &o, PMM_OK);
	if (!r)
		return;
	size_t s = 0;
	int mismatches = 0;
	for (int k = 1; k <= NBIG; k++)
		for (int i = 0; i < b.n[k]; i++, s++) {
			if (s >= r->nstep || r->step[s].k != (size_t)k ||
			    mask_of(r->step[s].in, d->p) != b.mask[k][i]) {
				mismatches++;
				continue;
			}
			const pmm_regress_result *f = r->step[s].fit;
			CHECK_REL(crit == PMM_CRIT_PRESS ? f->press : f->rss, b.score[k][i], 1e-9);
			CHECK(f->has_intercept == ((b.mask[k][i] >> icol & 1) != 0),
			      "intercept follows the constant column");
		}
	CHECK(mismatches == 0 && s == r->nstep,
	      "subsets (criterion %d, hierarchy %d) = brute force: %d mismatches, %zu vs %zu",
	      (int)crit, hier, mismatches, r->nstep, s);
	pmm_select_result_free(r);
}

static void test_subsets_brute_force(void)
{
	static const char *const names[NBIG] = {"v",   "vn",   "vnn",   "v|v|", "v|v|n", "v|v|nn",
						"vvv", "vvvn", "vvvnn", "0",    "n",     "nn"};
	pmm_design *d = mode_a(names, NBIG, SIGMA, 5, 1.0);
	int icol = column(d, "0");
	compare_subsets(d, icol, PMM_CRIT_BIC, 0);
	compare_subsets(d, icol, PMM_CRIT_PRESS, 0);
	compare_subsets(d, icol, PMM_CRIT_AIC, 1);
	pmm_design_free(d);
}

/* ---- branch and bound against the exhaustive enumeration ---- */

#define NBB 14
static const char *const BBNAMES[NBB] = {"0", "v", "r", "d", "n", "vn", "rn", "dn", "vvv",
					 "rrr", "ddd", "vrr", "vvr", "v|v|"};

/* Random columns (parity off: the terms only name them), y a combination
 * of a few plus noise; collinear pairs on request: column 5 = column 2 +
 * 1e-6 noise (kept, ill conditioned), column 9 = column 3 + 1e-9 noise (a
 * squared pivot ~1e-18 < 1e-13: every subset holding both is refused). */
static pmm_design *random_design(uint64_t seed, size_t n, int collinear)
{
	pmm_design *d = make_design(PMM_EQ_N, BBNAMES, NBB, n);
	rng g = {seed};
	for (size_t i = 0; d && i < n; i++) {
		double *x = d->X + i * NBB;
		x[0] = 1.0;
		for (size_t j = 1; j < NBB; j++)
			x[j] = rng_gauss(&g) + 0.5 * (j > 1 ? x[j - 1] : 0.0);
		if (collinear) {
			x[5] = x[2] + 1e-6 * rng_gauss(&g);
			x[9] = x[3] + 1e-9 * rng_gauss(&g);
		}
		d->y[i] = 2.0 + x[1] - 0.5 * x[2] + 0.3 * x[4] + 0.1 * x[7] - 0.05 * x[11] +
			  0.2 * rng_gauss(&g);
	}
	return d;
}

/* Both searches keep the same models, in the same order, with the same
 * RSS; branch and bound visits fewer. */
static void same_as_exhaustive(const pmm_design *d, const pmm_select_opts *o, const char *what)
{
	pmm_select_result *a = NULL, *b = NULL;
	pmm_error err = {0};
	int sa = pmm_select(d, o, &a, &err);
	int sb = pmm_select_run_exhaustive_(d, o, &b, &err);
	CHECK(sa == PMM_OK && sb == PMM_OK, "%s: %d %d (%s)", what, sa, sb, err.text);
	if (sa != PMM_OK || sb != PMM_OK)
		goto out;
	int same = a->nstep == b->nstep && a->chosen == b->chosen;
	for (size_t s = 0; same && s < a->nstep; s++) {
		same = a->step[s].k == b->step[s].k && memcmp(a->step[s].in, b->step[s].in, d->p) == 0;
		if (same)
			CHECK_REL(a->step[s].fit->rss, b->step[s].fit->rss, 1e-12);
	}
	CHECK(same, "%s: branch and bound keeps the exhaustive search's models (%zu vs %zu)", what,
	      a->nstep, b->nstep);
	/* + 1: the model of all candidates, scored as the root of the search
	 * even when max_size excludes it; + p: the greedy path that seeds the
	 * bounds scores at most one model of each size */
	CHECK(a->n_evaluated <= b->n_evaluated + 1 + d->p, "%s: %zu of %zu models", what,
	      a->n_evaluated, b->n_evaluated);
	/* the search alone (the bench's like-for-like figure against leaps):
	 * the same models, its BIC from its own RSS equal to the refit's */
	pmm_select_result *c = NULL;
	if (o->criterion != PMM_CRIT_PRESS) {
		int sc = pmm_select_run_rss_only_(d, o, &c, &err);
		CHECK(sc == PMM_OK && c->nstep == a->nstep, "%s: RSS only: %d, %zu steps", what, sc,
		      c ? c->nstep : 0);
		for (size_t s = 0; sc == PMM_OK && s < c->nstep && s < a->nstep; s++) {
			CHECK(c->step[s].fit == NULL && memcmp(c->step[s].in, a->step[s].in, d->p) == 0,
			      "%s: RSS only, step %zu: the same model, not refitted", what, s);
			const pmm_regress_result *f = a->step[s].fit;
			double bic = (double)f->n * log(f->rss / (double)f->n) +
				     (double)a->step[s].k * log((double)f->n);
			CHECK(fabs(c->step[s].criterion - bic) <= 1e-9 * fabs(bic),
			      "%s: RSS only, step %zu: BIC %.12g vs the refit's %.12g", what, s,
			      c->step[s].criterion, bic);
		}
		pmm_select_result_free(c);
	}
	printf("%s: branch and bound %zu models, exhaustive %zu, %zu kept\n", what, a->n_evaluated,
	       b->n_evaluated, a->nstep);
out:
	pmm_select_result_free(a);
	pmm_select_result_free(b);
}

static void test_branch_and_bound(void)
{
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.parity = 0;
	o.intercept_col = 0;
	unsigned char force[NBB] = {0};
	for (uint64_t seed = 1; seed <= 4; seed++) {
		pmm_design *d = random_design(seed, 60, 0);
		o.best_per_size = seed == 1 ? 1 : 3;
		same_as_exhaustive(d, &o, "random design");
		if (seed == 2) {
			o.max_size = 5;
			same_as_exhaustive(d, &o, "random design, max_size 5");
			o.max_size = 0;
			force[3] = 1;
			o.force_in = force;
			same_as_exhaustive(d, &o, "random design, d forced in");
			o.force_in = NULL;
		}
		pmm_design_free(d);
	}
	pmm_design *d = random_design(9, 60, 1);
	o.best_per_size = 3;
	same_as_exhaustive(d, &o, "near-collinear columns");
	pmm_design_free(d);

	/* A greedy trap for the seed: y = x1 - x2 with x1, x2 correlated
	 * (0.9), and x3 = y + noise of SD 0.6 alone the best single column.
	 * Forward selection takes x3 first, so the greedy path that seeds the
	 * bounds (sizes 4 up: 1..3 are enumerated) holds x3 in every model,
	 * while every best model of size 2 up holds the pair {x1, x2} (exact
	 * but for the small noise): the seed must only tighten the bounds,
	 * never decide. */
	d = random_design(5, 60, 0);
	rng g = {77};
	for (size_t i = 0; d && i < 60; i++) {
		double *x = d->X + i * NBB, z = rng_gauss(&g);
		x[1] = z + 0.3 * rng_gauss(&g);
		x[2] = z + 0.3 * rng_gauss(&g);
		d->y[i] = x[1] - x[2] + 0.01 * rng_gauss(&g);
		x[3] = d->y[i] + 0.6 * rng_gauss(&g);
	}
	o.best_per_size = 1;
	same_as_exhaustive(d, &o, "greedy trap");
	pmm_select_result *gr = run(d, &o, PMM_OK);
	for (size_t s = 0; gr && s < gr->nstep; s++)
		if (gr->step[s].k >= 2)
			CHECK((mask_of(gr->step[s].in, NBB) & 6u) == 6u &&
			      (gr->step[s].k > 2 || mask_of(gr->step[s].in, NBB) == 6u),
			      "greedy trap: size %zu holds {v, r}, mask %u", gr->step[s].k,
			      mask_of(gr->step[s].in, NBB));
	pmm_select_result_free(gr);
	pmm_design_free(d);

	/* Ties: a 2^5 factorial's five main effects and five two-factor
	 * interactions are orthogonal columns of one norm; y = their sum plus
	 * the (orthogonal) three-factor interaction, so every model of size k
	 * has RSS 32 (11 - k): all subsets of a size tie, and the rule of
	 * docs/selection.md (the smaller column mask first) decides. */
	static const char *const tie_names[10] = {"v", "r", "d", "n", "vn", "rn", "dn", "vvv",
						  "rrr", "ddd"};
	d = make_design(PMM_EQ_N, tie_names, 10, 32);
	for (size_t i = 0; d && i < 32; i++) {
		double f[5];
		for (int b = 0; b < 5; b++)
			f[b] = (i >> b & 1) ? 1.0 : -1.0;
		double *x = d->X + i * 10;
		for (int b = 0; b < 5; b++)
			x[b] = f[b];
		x[5] = f[0] * f[1];
		x[6] = f[1] * f[2];
		x[7] = f[2] * f[3];
		x[8] = f[3] * f[4];
		x[9] = f[4] * f[0];
		d->y[i] = f[0] * f[1] * f[2];
		for (int j = 0; j < 10; j++)
			d->y[i] += x[j];
	}
	o.intercept_col = -1;
	o.best_per_size = 3;
	same_as_exhaustive(d, &o, "exact ties");
	pmm_select_result *r = run(d, &o, PMM_OK);
	for (size_t s = 0; r && s < r->nstep; s++) {
		CHECK_REL(r->step[s].fit->rss, 32.0 * (11.0 - (double)r->step[s].k), 1e-12);
		static const unsigned size2[3] = {3, 5, 6}; /* {v,r}, {v,d}, {r,d} */
		if (r->step[s].k == 2)
			CHECK(s >= 3 && s < 6 && mask_of(r->step[s].in, 10) == size2[s - 3],
			      "tie at size 2, rank %zu: mask %u", s - 2, mask_of(r->step[s].in, 10));
	}
	pmm_select_result_free(r);
	pmm_design_free(d);
}

/* Polynomial terms of random manoeuvring states, the kind of design of
 * bench_select: v, v|v| and vvv (r, d alike) are strongly correlated, so
 * the branch and bound scores its children from the inverse of each
 * node's trailing block at large condition numbers (the near-collinear
 * design of test_branch_and_bound is the one where it falls back to
 * Givens rotations, at the nodes that hold the 1e-9 pair). The
 * kept models must be the exhaustive search's, with 1 and 3 per size,
 * hierarchy on, and y nearly exact (R^2 about 1 - 1e-6: the RSS of the
 * children are small differences of the node's). */
static void test_branch_and_bound_polynomial(void)
{
	static const char *const names[16] = {"0",   "n",    "v",    "r",    "d",   "vn",
					      "rn",  "dn",   "v|v|", "r|r|", "d|d|", "vvr",
					      "vrr", "vvv",  "rrr",  "ddd"};
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_SUBSETS;
	o.parity = 0;
	o.intercept_col = 0;
	for (int noise = 0; noise < 2; noise++) {
		pmm_design *d = make_design(PMM_EQ_N, names, 16, 150);
		rng g = {2024 + (uint64_t)noise};
		for (size_t i = 0; d && i < d->n; i++) {
			pmm_state st = {0};
			st.v = 0.3 * (2.0 * rng_u01(&g) - 1.0);
			st.r = 0.6 * (2.0 * rng_u01(&g) - 1.0);
			st.d = 0.6 * (2.0 * rng_u01(&g) - 1.0);
			st.n = 0.5 + rng_u01(&g);
			for (size_t j = 0; j < d->p; j++)
				d->X[i * d->p + j] = pmm_term_value(&d->term[j], &st);
			d->y[i] = -2e-5 - 1680e-5 * st.v - 348e-5 * st.r - 160e-5 * st.d +
				  135e-5 * st.v * st.n + 364e-5 * st.v * fabs(st.v) -
				  3000e-5 * st.v * st.v * st.r +
				  (noise ? 1e-4 : 1e-6) * rng_gauss(&g);
		}
		o.best_per_size = 1;
		o.hierarchy = 0;
		same_as_exhaustive(d, &o, noise ? "polynomial terms" : "polynomial terms, nearly exact");
		o.best_per_size = 3;
		same_as_exhaustive(d, &o, noise ? "polynomial terms, 3 per size"
						: "polynomial terms, nearly exact, 3 per size");
		o.hierarchy = 1;
		same_as_exhaustive(d, &o, "polynomial terms, hierarchy");
		pmm_design_free(d);
	}
}

/* ---- refits from the updated QR against refits from scratch ---- */

/* The updated QR (regress_update.c) against the workspace's QR of each
 * subset from the compressed columns: along a random walk of 300 adds and
 * drops (past the resets of move_to), the RSS of the model, and of every
 * model one column away, to 1e-11 relative. */
static void test_qr_update(void)
{
	pmm_design *d = random_design(11, 90, 0);
	pmm_regress_ws *ws = NULL;
	pmm_qrup_ *u = NULL;
	if (!d || pmm_regress_ws_new(d->X, d->y, d->n, d->p, &ws) != PMM_OK ||
	    pmm_qrup_alloc_(pmm_regress_ws_triangle_(ws), NBB, pmm_regress_ws_scale_(ws)[NBB], &u) !=
		    PMM_OK) {
		CHECK(0, "qr update: setup");
		goto out;
	}
	rng g = {5};
	unsigned char in[NBB] = {0};
	double work[(NBB + 1) * (NBB + 1)];
	size_t cols[NBB], bad = 0, checked = 0;
	for (int step = 0; step < 300; step++) {
		size_t j = (size_t)(rng_u01(&g) * NBB) % NBB;
		in[j] = !in[j];
		int st = step % 3 == 0 ? pmm_qrup_move_to_(u, in)
					: in[j] ? pmm_qrup_add_(u, j) : pmm_qrup_drop_(u, j);
		CHECK(st == PMM_OK && pmm_qrup_k_(u) == pmm_select_count_(in, NBB),
		      "qr update: step %d", step);
		for (long t = -1; t < (long)NBB; t++) {
			size_t k = 0;
			for (size_t l = 0; l < NBB; l++)
				if ((in[l] != 0) != ((long)l == t))
					cols[k++] = l;
			double ref, got = t < 0 ? pmm_qrup_rss_(u)
					    : in[t] ? pmm_qrup_rss_dropped_(u, (size_t)t, work)
						    : pmm_qrup_rss_added_(u, (size_t)t, 1e-12);
			if (k == 0 || k >= NBB || pmm_regress_ws_rss(ws, cols, k, PMM_RSS_ACCURATE,
								     &ref) != PMM_OK)
				continue;
			checked++;
			if (!(fabs(got - ref) <= 1e-11 * ref)) {
				bad++;
				CHECK(0, "qr update: step %d, toggle %ld: %.17g against %.17g", step, t,
				      got, ref);
			}
		}
	}
	CHECK(bad == 0 && checked > 3000, "qr update: %zu RSS checked", checked);
	printf("qr update: %zu RSS of models on and next to a 300-step walk agree\n", checked);
out:
	pmm_qrup_free_(u);
	pmm_regress_ws_free(ws);
	pmm_design_free(d);
}

/* |a - b| within rel of the larger, or of floor (for values that are
 * zero to rounding, such as a residual mean). NaN and inf must agree. */
static int agrees(double a, double b, double rel, double floor)
{
	if (isnan(a) || isnan(b))
		return isnan(a) && isnan(b);
	if (isinf(a) || isinf(b))
		return a == b;
	return fabs(a - b) <= rel * fmax(fmax(fabs(a), fabs(b)), floor);
}

/* Every statistic of fit u (updated) against s (scratch), to 1e-10
 * relative; the n-vectors relative to their largest entry. Returns the
 * number of disagreements (each one reported). */
static int fits_agree(const pmm_regress_result *u, const pmm_regress_result *s, const char *what)
{
	const double R = 1e-10;
	int bad = 0;
#define AGREE(field, fl)                                                              \
	do {                                                                          \
		if (!agrees(u->field, s->field, R, fl)) {                             \
			bad++;                                                        \
			CHECK(0, "%s: " #field " %.17g updated, %.17g scratch", what, \
			      (double)u->field, (double)s->field);                    \
		}                                                                     \
	} while (0)
	if (u->ncol != s->ncol || u->rank != s->rank || u->df_resid != s->df_resid ||
	    u->status != s->status) {
		CHECK(0, "%s: shapes differ", what);
		return 1;
	}
	AGREE(rss, 0.0);
	AGREE(tss, 0.0);
	AGREE(s, 0.0);
	AGREE(r2, 1.0); /* of 1: the constant alone has R^2 = 0 +- rounding */
	AGREE(adj_r2, 1.0);
	if (s->r2 > 1e-6)
		AGREE(r, 0.0);
	AGREE(f, 0.0);
	AGREE(f_p, 1e-300);
	AGREE(t_crit, 0.0);
	AGREE(f_crit, 0.0);
	AGREE(aic, 1.0);
	AGREE(bic, 1.0);
	AGREE(press, 0.0);
	AGREE(cond, 0.0);
	double emax = 0.0;
	for (size_t c = 0; c < s->ncol; c++) {
		AGREE(coef[c].value, s->coef[c].se * 1e-6); /* within 1e-16 SE when zero */
		AGREE(coef[c].se, 0.0);
		AGREE(coef[c].t, 1e-6);
		AGREE(coef[c].p_value, 1e-300);
		AGREE(coef[c].vif, 0.0);
		AGREE(coef[c].ci_low, s->coef[c].se);
		AGREE(coef[c].ci_high, s->coef[c].se);
	}
	for (size_t a = 0; a < s->ncol; a++) /* relative to sqrt(c_aa c_bb) */
		for (size_t b = 0; b < s->ncol; b++)
			AGREE(cov_unscaled[a * s->ncol + b],
			      sqrt(fabs(s->cov_unscaled[a * s->ncol + a] *
					s->cov_unscaled[b * s->ncol + b])));
	for (size_t i = 0; s->resid && i < s->n; i++)
		emax = fmax(emax, fabs(s->resid[i]));
	for (size_t i = 0; s->resid && i < s->n; i++) {
		AGREE(resid[i], emax);
		AGREE(fitted[i], emax);
		AGREE(leverage[i], 0.0);
	}
#undef AGREE
	return bad;
}

/* pmm_select_run_updated_ (models refitted from the updated QR wherever
 * the refinement rule allows, whatever the size of the design) against
 * pmm_select_run_scratch_ (every model from scratch):
 * the same path, the same texts, every statistic to 1e-10 relative.
 * Returns the number of models the updated run took from the update
 * (a fit with refined == 0 and k > 0), to show the test exercised it. */
static size_t same_as_scratch(const pmm_design *d, const pmm_select_opts *o, const char *what)
{
	pmm_select_result *u = NULL, *s = NULL;
	pmm_error e1 = {0}, e2 = {0};
	int st1 = pmm_select_run_updated_(d, o, &u, &e1), st2 = pmm_select_run_scratch_(d, o, &s, &e2);
	size_t updated = 0;
	CHECK(st1 == st2, "%s: status %d updated, %d scratch", what, st1, st2);
	if (st1 != PMM_OK || st2 != PMM_OK)
		goto out;
	CHECK(u->nstep == s->nstep && u->chosen == s->chosen, "%s: %zu steps, chosen %zu; "
	      "scratch %zu, %zu", what, u->nstep, u->chosen, s->nstep, s->chosen);
	CHECK(strcmp(u->why, s->why) == 0, "%s: why\n  %s\n  %s", what, u->why, s->why);
	for (size_t i = 0; i < u->nstep && i < s->nstep; i++) {
		const pmm_select_step *a = &u->step[i], *b = &s->step[i];
		char label[160];
		snprintf(label, sizeof label, "%s, step %zu (%zu terms)", what, i, a->k);
		CHECK(memcmp(a->in, b->in, d->p) == 0, "%s: same model", label);
		CHECK(strcmp(a->why, b->why) == 0, "%s: why\n  %s\n  %s", label, a->why, b->why);
		CHECK(agrees(a->stat, b->stat, 1e-10, 0.0) && agrees(a->p_value, b->p_value, 1e-10, 1e-300),
		      "%s: stat %.17g / %.17g", label, a->stat, b->stat);
		if (memcmp(a->in, b->in, d->p) != 0)
			break;
		fits_agree(a->fit, b->fit, label);
		updated += a->k > 0 && !a->fit->refined;
	}
out:
	pmm_select_result_free(u);
	pmm_select_result_free(s);
	return updated;
}

/* Random designs (an intercept and correlated columns), every method;
 * near-collinear ones (the refinement rule sends those models to the
 * full path, and everything else must still agree); the Table-2 design
 * of mode A; a design with a moderately collinear pair whose fits stay on
 * the fast path (cond in the hundreds). */
static void test_updated_refits(void)
{
	static const pmm_select_method m[4] = {PMM_SELECT_BACKWARD, PMM_SELECT_FORWARD,
					       PMM_SELECT_STEPWISE, PMM_SELECT_SUBSETS};
	static const char *const mname[4] = {"backward", "forward", "stepwise", "subsets"};
	size_t updated = 0;
	for (int collinear = 0; collinear <= 1; collinear++)
		for (uint64_t seed = 1; seed <= 4; seed++) {
			pmm_design *d = random_design(100 + seed, 40 + 20 * seed, collinear);
			if (!d)
				continue;
			if (seed == 4 && !collinear) /* moderately collinear: cond ~ 100 */
				for (size_t i = 0; i < d->n; i++)
					d->X[i * NBB + 6] = d->X[i * NBB + 4] + 0.05 * d->X[i * NBB + 6];
			for (int k = 0; k < 4; k++) {
				pmm_select_opts o;
				pmm_select_default(&o);
				o.method = m[k];
				o.parity = 0;
				o.intercept_col = 0;
				o.best_per_size = 2;
				o.p_enter = 0.2; /* long paths */
				o.p_remove = 0.25;
				o.alpha = 0.01;
				char what[96];
				snprintf(what, sizeof what, "%s, seed %llu%s", mname[k],
					 (unsigned long long)seed, collinear ? ", collinear" : "");
				updated += same_as_scratch(d, &o, what);
			}
			pmm_design_free(d);
		}
	CHECK(updated > 100, "%zu models refitted from the update", updated);
	pmm_design *d = mode_a(SIX, 6, SIGMA, SEED, 0.0);
	pmm_select_opts o;
	pmm_select_default(&o);
	for (int k = 0; d && k < 4; k++) {
		o.method = m[k];
		size_t n = same_as_scratch(d, &o, mname[k]);
		printf("  Table 2 design, %s: %zu of its models from the updated QR\n", mname[k], n);
		if (k == 0)
			CHECK(n >= 1, "backward's model 4 from the update");
	}
	pmm_design_free(d);
	/* the rule: a small design is refitted from scratch bit for bit (the
	 * Esso Osaka outputs stay as they were), a large one from the update */
	for (int big = 0; big <= 1; big++) {
		pmm_design *dd = random_design(7, big ? 400 : 150, 0); /* n (p+1)^2: 90 000, 33 750 */
		pmm_select_opts ob;
		pmm_select_default(&ob);
		ob.parity = 0;
		ob.intercept_col = 0;
		for (int k = 0; dd && k < 4; k++) {
			ob.method = m[k];
			pmm_select_result *a = NULL, *b = NULL;
			pmm_error e1 = {0}, e2 = {0};
			int s1 = pmm_select(dd, &ob, &a, &e1);
			int s2 = big ? pmm_select_run_updated_(dd, &ob, &b, &e2)
				     : pmm_select_run_scratch_(dd, &ob, &b, &e2);
			CHECK(s1 == PMM_OK && s2 == PMM_OK && same_result(a, b),
			      "%s, %zu rows: pmm_select refits %s", mname[k], dd->n,
			      big ? "from the update" : "from scratch");
			pmm_select_result_free(a);
			pmm_select_result_free(b);
		}
		pmm_design_free(dd);
	}
}

int main(void)
{
	test_table2_model1();
	test_table2_backward();
	test_table2_other_methods();
	test_hierarchy();
	test_hierarchy_parents();
	test_forced();
	test_refusals();
	test_parity();
	test_aliased();
	test_eta_children();
	test_cycle_guard();
	test_determinism();
	test_bounds_and_cp();
	test_subsets_brute_force();
	test_branch_and_bound();
	test_branch_and_bound_polynomial();
	test_qr_update();
	test_updated_refits();
	return CHECK_DONE();
}
