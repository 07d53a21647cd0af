/* Tests of the model (lib/model*.c): the Esso Osaka reference files hold
 * Tables 3-5 as read (shared/docs/esso-osaka-reading.md) in both readings of
 * the cross-coupling rows; evaluation reproduces the right-hand sides of
 * equation (5) (hydrodynamic part); the astern overlay replaces the second
 * X block; write then read is bit-identical; every bad file gives its error
 * code, line and column; the check reports parity breaches as warnings. */
#include "check.h"
#include "tmpdir.h"

#include <pmm/model.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define REF_DIR PMM_SOURCE_DIR "/testdata/esso-osaka/models/"

static char tmpdir[64];

static pmm_model *load(const char *path)
{
	pmm_model *m = NULL;
	pmm_error err = {0};
	int st = pmm_model_read(path, &m, &err);
	char buf[1200];
	CHECK(st == PMM_OK, "read %s: %s", path,
	      pmm_error_format(&err, buf, sizeof buf));
	return m;
}

static size_t find(const pmm_model *m, double h_T, double Fn, int regime)
{
	size_t i = 0;
	int st = pmm_model_find(m, h_T, Fn, regime, 1e-9, &i);
	CHECK(st == PMM_OK, "condition h/T %g Fn %g regime %d", h_T, Fn, regime);
	return i;
}

static double get(const pmm_model *m, size_t ci, int eq, const char *term)
{
	double v = NAN;
	int st = pmm_model_get(m, ci, eq, term, &v);
	CHECK(st == PMM_OK, "%c'%s in condition %zu: %d", "XYN"[eq], term, ci, st);
	return v;
}

/* ---- the reference files ---- */

/* Spot checks against the reading's Tables 3-5 (values times 1e5). */
static void test_reference_values(void)
{
	pmm_model *m = load(REF_DIR "esso-osaka-labelled.csv");
	if (!m)
		return;
	CHECK(pmm_model_condition_count(m) == 6, "3 depths x (ahead, astern)");
	size_t deep = find(m, 11.9, 0.0655, PMM_REGIME_AHEAD);
	size_t mid = find(m, 1.5, 0.0655, PMM_REGIME_AHEAD);
	size_t shal = find(m, 1.2, 0.0655, PMM_REGIME_AHEAD);
	CHECK_REL(get(m, deep, PMM_EQ_X, "u."), -92.2e-5, 1e-15);
	CHECK_REL(get(m, mid, PMM_EQ_X, "vr"), 1487.2e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_X, "nn"), 141.3e-5, 1e-15); /* revised eta rows */
	CHECK_REL(get(m, deep, PMM_EQ_X, "n"), -22.2e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_X, "nn"), 128.9e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_X, "ddn"), -20.0e-5, 1e-15);
	CHECK(get(m, deep, PMM_EQ_X, "vv") == 0.0, "X'vv assumed 0");
	CHECK(get(m, deep, PMM_EQ_X, "vvn") == 0.0, "X'vveta assumed 0");
	CHECK_REL(get(m, mid, PMM_EQ_Y, "v|v|"), -19000.0e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_Y, "r"), 816.4e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_Y, "v."), -7456.2e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_Y, "dn"), 210.0e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_Y, "d|d|"), -340.0e-5, 1e-15);
	CHECK_REL(get(m, mid, PMM_EQ_N, "v"), -1680.0e-5, 1e-15);
	CHECK_REL(get(m, mid, PMM_EQ_N, "v|v|"), 364.0e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_N, "vn"), 613.5e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_N, "dn"), -101.6e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_N, "r."), -90.6e-5, 1e-15);
	/* X'0 + X'eta + X'etaeta = 0 at eta = 1 (self-propulsion): exactly in
	 * deep water and at h/T 1.2, 0.6e-5 off at h/T 1.5. */
	size_t conds[3] = { deep, mid, shal };
	for (int i = 0; i < 3; i++)
		CHECK_NEAR(get(m, conds[i], PMM_EQ_X, "0") +
				   get(m, conds[i], PMM_EQ_X, "n") +
				   get(m, conds[i], PMM_EQ_X, "nn"),
			   0.0, i == 1 ? 0.61e-5 : 1e-15);
	/* As labelled: Y'vrr = 6700.9e-5, N'vrr = -3000.5e-5 in deep water. */
	CHECK_REL(get(m, deep, PMM_EQ_Y, "vrr"), 6700.9e-5, 1e-15);
	CHECK(get(m, deep, PMM_EQ_Y, "vvr") == 0.0, "Y'vvr deep");
	CHECK_REL(get(m, deep, PMM_EQ_N, "vrr"), -3000.5e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_Y, "vvr"), -5237.9e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_N, "vvr"), 2618.7e-5, 1e-15);

	const pmm_condition *c = pmm_model_condition(m, deep);
	CHECK_REL(c->mass[PMM_MASS_M].value, 1843.8e-5, 1e-15);
	CHECK(c->mass[PMM_MASS_M].source == PMM_SOURCE_MEASURED, "m' measured");
	CHECK_REL(c->mass[PMM_MASS_IZ].value, 1843.8e-5 / 16, 1e-15);
	CHECK(c->mass[PMM_MASS_IZ].source == PMM_SOURCE_ASSUMED, "I'z assumed");
	CHECK(c->mass[PMM_MASS_XG].value == 0.0 &&
		      c->mass[PMM_MASS_XG].source == PMM_SOURCE_ASSUMED,
	      "x'G = 0 assumed");
	CHECK(c->mass[PMM_MASS_IZ].note &&
		      strstr(c->mass[PMM_MASS_IZ].note, "0.25 Lpp"),
	      "I'z note states the radius of gyration");
	CHECK_REL(c->speed.value, 0.5848, 1e-15);
	CHECK(c->ncoef[PMM_EQ_X] == 10 && c->ncoef[PMM_EQ_Y] == 15 &&
		      c->ncoef[PMM_EQ_N] == 15,
	      "terms per equation: %zu %zu %zu", c->ncoef[0], c->ncoef[1],
	      c->ncoef[2]);
	CHECK_REL(pmm_model_ship(m, PMM_SHIP_LPP)->value, 8.125, 1e-15);
	CHECK_REL(pmm_model_ship(m, PMM_SHIP_SCALE)->value, 40.0, 1e-15);

	/* The second X block (Table 3, Fn 0.0319, after propeller reversing). */
	size_t ast = find(m, 1.5, 0.0319, PMM_REGIME_ASTERN);
	const pmm_condition *a = pmm_model_condition(m, ast);
	CHECK(a->ncoef[PMM_EQ_X] == 3 && a->ncoef[PMM_EQ_Y] == 0 &&
		      a->ncoef[PMM_EQ_N] == 0, "astern block holds 3 X terms");
	CHECK_REL(get(m, ast, PMM_EQ_X, "0"), -135.0e-5, 1e-15);
	CHECK_REL(get(m, ast, PMM_EQ_X, "n"), 90.0e-5, 1e-15);
	CHECK_REL(get(m, ast, PMM_EQ_X, "nn"), -30.0e-5, 1e-15);
	CHECK_REL(a->speed.value, 0.2848, 1e-15);
	size_t none;
	CHECK(pmm_model_find(m, 1.5, 0.0319, PMM_REGIME_AHEAD, 1e-9, &none) ==
		      PMM_ENOTFOUND, "no ahead condition at Fn 0.0319");

	/* Every reference term obeys the parity rule. */
	size_t count = 99;
	pmm_model_check(m, NULL, 0, &count);
	CHECK(count == 0, "labelled reference: %zu issues", count);
	pmm_model_free(m);
}

static void test_reference_exchanged(void)
{
	pmm_model *m = load(REF_DIR "esso-osaka-exchanged.csv");
	if (!m)
		return;
	size_t deep = find(m, 11.9, 0.0655, PMM_REGIME_AHEAD);
	size_t shal = find(m, 1.2, 0.0655, PMM_REGIME_AHEAD);
	CHECK_REL(get(m, deep, PMM_EQ_Y, "vvr"), 6700.9e-5, 1e-15);
	CHECK_REL(get(m, deep, PMM_EQ_N, "vvr"), -3000.5e-5, 1e-15);
	CHECK(get(m, deep, PMM_EQ_Y, "vrr") == 0.0, "Y'vrr deep");
	CHECK_REL(get(m, shal, PMM_EQ_Y, "vrr"), -5237.9e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_N, "vrr"), 2618.7e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_Y, "vvr"), 47580.8e-5, 1e-15);
	CHECK_REL(get(m, shal, PMM_EQ_N, "vvr"), -18991.0e-5, 1e-15);
	size_t count = 99;
	pmm_model_check(m, NULL, 0, &count);
	CHECK(count == 0, "exchanged reference: %zu issues", count);
	pmm_model_free(m);
}

/* ---- evaluation ---- */

static const pmm_state state1 = { 0.0, 0.1, -0.2, 0.3, 1.1, 0.01, -0.02, 0.03 };

/* The right-hand sides of eq. (5), deep water, labels exchanged, written out
 * term by term with the table values, the added-mass terms moved to the
 * right (X'u. u.', Y'v. v.' + Y'r. r.', N'v. v.' + N'r. r.'), no m'. */
static void test_eval_equation_5(void)
{
	pmm_model *m = load(REF_DIR "esso-osaka-exchanged.csv");
	if (!m)
		return;
	size_t deep = find(m, 11.9, 0.0655, PMM_REGIME_AHEAD);
	pmm_model_compiled *c = NULL;
	CHECK(pmm_model_compile(m, deep, PMM_MODEL_NO_OVERLAY, &c) == PMM_OK,
	      "compile");
	if (!c) {
		pmm_model_free(m);
		return;
	}
	const double v = 0.1, r = -0.2, d = 0.3, n = 1.1;
	const double ud = 0.01, vd = -0.02, rd = 0.03;
	double X = -92.2e-5 * ud - 106.7e-5 - 22.2e-5 * n + 128.9e-5 * n * n +
		   0 * v * v + 1264.5e-5 * v * r + 164.3e-5 * r * r -
		   54.0e-5 * d * d + 0 * v * v * n - 20.0e-5 * d * d * n;
	double Y = -1694.0e-5 * vd - 87.9e-5 * rd + 2.0e-5 + 2.0e-5 * n -
		   2090.0e-5 * v - 330.4e-5 * v * n - 1507.0e-5 * v * fabs(v) +
		   816.4e-5 * r + 169.4e-5 * r * fabs(r) + 0 * v * r * r +
		   6700.9e-5 * v * v * r + 310.0e-5 * d + 210.0e-5 * d * n +
		   135.0e-5 * d * d * d - 340.0e-5 * d * fabs(d);
	double N = -28.2e-5 * vd - 90.6e-5 * rd - 1.0e-5 - 1.0e-5 * n -
		   910.0e-5 * v + 90.0e-5 * v * n + 452.0e-5 * v * fabs(v) -
		   338.5e-5 * r - 179.4e-5 * r * fabs(r) + 0 * v * r * r -
		   3000.5e-5 * v * v * r - 155.0e-5 * d - 105.0e-5 * d * n -
		   67.0e-5 * d * d * d + 170.0e-5 * d * fabs(d);
	double f[3];
	pmm_model_eval(c, &state1, f);
	CHECK_NEAR(f[PMM_EQ_X], X, 1e-17);
	CHECK_NEAR(f[PMM_EQ_Y], Y, 1e-17);
	CHECK_NEAR(f[PMM_EQ_N], N, 1e-17);

	/* Split: forces without acceleration terms + added-mass matrix. */
	double f0[3], a[3][3];
	CHECK(pmm_model_eval_split(c, &state1, f0, a) == PMM_OK, "split");
	CHECK_REL(a[0][0], -92.2e-5, 1e-15);
	CHECK_REL(a[1][1], -1694.0e-5, 1e-15);
	CHECK_REL(a[1][2], -87.9e-5, 1e-15);
	CHECK_REL(a[2][1], -28.2e-5, 1e-15);
	CHECK_REL(a[2][2], -90.6e-5, 1e-15);
	CHECK(a[0][1] == 0 && a[0][2] == 0 && a[1][0] == 0 && a[2][0] == 0,
	      "no surge-sway added-mass coupling");
	double acc[3] = { ud, vd, rd };
	for (int i = 0; i < 3; i++) {
		double g = f0[i];
		for (int j = 0; j < 3; j++)
			g += a[i][j] * acc[j];
		CHECK_NEAR(g, f[i], 1e-17);
	}
	double mass[3];
	pmm_model_compiled_mass(c, mass);
	CHECK_REL(mass[PMM_MASS_M], 1843.8e-5, 1e-15);
	pmm_model_compiled_free(c);
	pmm_model_free(m);
}

/* The compiled evaluation equals the term-by-term sum at random states. */
static void test_eval_matches_terms(void)
{
	pmm_model *m = load(REF_DIR "esso-osaka-labelled.csv");
	if (!m)
		return;
	srand(12345);
	for (size_t ci = 0; ci < pmm_model_condition_count(m); ci++) {
		pmm_model_compiled *c = NULL;
		if (pmm_model_compile(m, ci, PMM_MODEL_NO_OVERLAY, &c) != PMM_OK)
			continue;
		const pmm_condition *cd = pmm_model_condition(m, ci);
		for (int k = 0; k < 50; k++) {
			pmm_state s;
			double *p = &s.u;
			for (int j = 0; j < 8; j++)
				p[j] = 2.0 * rand() / RAND_MAX - 1.0;
			double f[3];
			pmm_model_eval(c, &s, f);
			for (int eq = 0; eq < 3; eq++) {
				double want = 0;
				for (size_t t = 0; t < cd->ncoef[eq]; t++)
					want += cd->coef[eq][t].value *
						pmm_term_value(&cd->coef[eq][t].term, &s);
				CHECK_NEAR(f[eq], want, 1e-15);
			}
		}
		pmm_model_compiled_free(c);
	}
	pmm_model_free(m);
}

/* The astern block replaces X'0, X'eta, X'etaeta of the ahead condition. */
static void test_overlay(void)
{
	pmm_model *m = load(REF_DIR "esso-osaka-exchanged.csv");
	if (!m)
		return;
	size_t ahead = find(m, 11.9, 0.0655, PMM_REGIME_AHEAD);
	size_t astern = find(m, 11.9, 0.0319, PMM_REGIME_ASTERN);
	pmm_model_compiled *a = NULL, *b = NULL;
	CHECK(pmm_model_compile(m, ahead, PMM_MODEL_NO_OVERLAY, &a) == PMM_OK, "a");
	CHECK(pmm_model_compile(m, ahead, astern, &b) == PMM_OK, "b");
	if (a && b) {
		pmm_state s = state1;
		s.n = -0.8; /* propeller astern */
		double fa[3], fb[3];
		pmm_model_eval(a, &s, fa);
		pmm_model_eval(b, &s, fb);
		double old = -106.7e-5 - 22.2e-5 * s.n + 128.9e-5 * s.n * s.n;
		double new = -99.0e-5 + 138.0e-5 * s.n - 13.0e-5 * s.n * s.n;
		CHECK_NEAR(fb[0] - fa[0], new - old, 1e-17);
		CHECK(fa[1] == fb[1] && fa[2] == fb[2], "Y and N unchanged");
	}
	pmm_model_compiled_free(a);
	pmm_model_compiled_free(b);
	pmm_model_free(m);

	/* Overlay terms the base lacks are added; shared ones replaced. */
	m = pmm_model_new();
	size_t i, j;
	pmm_model_add_condition(m, 2.0, 0.0655, PMM_REGIME_AHEAD, &i);
	pmm_model_add_condition(m, 2.0, 0.0319, PMM_REGIME_ASTERN, &j);
	pmm_model_set(m, i, PMM_EQ_X, "nn", -2e-4, 0);
	pmm_model_set(m, i, PMM_EQ_Y, "v", -0.02, 0);
	pmm_model_set(m, j, PMM_EQ_X, "nn", -5e-4, 0);
	pmm_model_set(m, j, PMM_EQ_X, "n|n|", 3e-4, 0);
	pmm_model_set(m, j, PMM_EQ_N, "v", 0.01, 0);
	pmm_model_compiled *o = NULL;
	CHECK(pmm_model_compile(m, i, j, &o) == PMM_OK, "compile overlay");
	if (o) {
		double f[3];
		pmm_model_eval(o, &state1, f);
		double n = state1.n;
		CHECK_NEAR(f[0], -5e-4 * n * n + 3e-4 * n * fabs(n), 1e-18);
		CHECK_NEAR(f[1], -0.02 * state1.v, 1e-18);
		CHECK_NEAR(f[2], 0.01 * state1.v, 1e-18);
	}
	pmm_model_compiled_free(o);
	pmm_model_compiled *bad = NULL;
	CHECK(pmm_model_compile(m, 99, PMM_MODEL_NO_OVERLAY, &bad) == PMM_EINVAL,
	      "bad index");
	CHECK(pmm_model_compile(m, i, 99, &bad) == PMM_EINVAL && !bad,
	      "bad overlay");
	pmm_model_free(m);
}

/* ---- building, writing, reading ---- */

static double awkward(int k)
{
	static const double v[] = { 0.1, 1.0 / 3.0, -2.0 / 7.0, 1e-300,
				    -0.0, 6.02214076e23, 5e-324,
				    0.30000000000000004, -1843.8e-5 };
	return v[k % (int)(sizeof v / sizeof v[0])] * (1 + k / 9);
}

static pmm_model *build_model(void)
{
	static const char *const terms[] = { "v", "r", "v|v|", "vrr", "vvr",
					     "d", "dn", "0", "n", "v.", "r." };
	pmm_model *m = pmm_model_new();
	size_t a, b;
	CHECK(pmm_model_add_condition(m, 1.0 / 3.0, 0.0655, PMM_REGIME_AHEAD, &a) == PMM_OK, "add a");
	CHECK(pmm_model_add_condition(m, 11.9, 0.0319, PMM_REGIME_ASTERN, &b) == PMM_OK, "add b");
	pmm_model_set_ship(m, PMM_SHIP_LPP, 8.125, PMM_SOURCE_MEASURED, "L, \"pp\"", 0);
	pmm_model_set_speed(m, a, 0.5848, PMM_SOURCE_MEASURED, "a note, with \"quotes\"", 0);
	for (int i = 0; i < PMM_MASS_COUNT; i++) {
		pmm_model_set_mass(m, a, i, awkward(i + 1), PMM_SOURCE_ASSUMED, NULL, 0);
		pmm_model_set_mass(m, b, i, awkward(i + 4), PMM_SOURCE_MEASURED, "b", 0);
	}
	int k = 0;
	for (int eq = 0; eq < PMM_EQ_COUNT; eq++) {
		for (size_t i = 0; i < sizeof terms / sizeof terms[0]; i++, k++) {
			pmm_coef cf = { .value = awkward(k), .se = NAN, .t = NAN,
					.source = PMM_SOURCE_FITTED, .note = NULL };
			pmm_term_parse(terms[i], &cf.term, NULL);
			if (k % 2) {
				cf.se = awkward(k + 3);
				cf.t = awkward(k + 5);
			}
			if (k % 5 == 0)
				cf.note = "from a fit, \"stepwise\"";
			CHECK(pmm_model_set_coef(m, k % 3 ? a : b, eq, &cf) == PMM_OK,
			      "set %s", terms[i]);
		}
	}
	return m;
}

static int same_double(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

static int same_text(const char *a, const char *b)
{
	return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

static int same_quantity(const pmm_quantity *a, const pmm_quantity *b)
{
	return same_double(a->value, b->value) && a->source == b->source &&
	       same_text(a->note, b->note);
}

static void compare_models(const pmm_model *x, const pmm_model *y)
{
	CHECK(pmm_model_condition_count(x) == pmm_model_condition_count(y),
	      "condition count");
	for (int i = 0; i < PMM_SHIP_COUNT; i++)
		CHECK(same_quantity(pmm_model_ship(x, i), pmm_model_ship(y, i)),
		      "ship %d", i);
	for (size_t i = 0; i < pmm_model_condition_count(x); i++) {
		const pmm_condition *a = pmm_model_condition(x, i);
		const pmm_condition *b = pmm_model_condition(y, i);
		if (!b)
			return;
		CHECK(same_double(a->h_T, b->h_T) && same_double(a->Fn, b->Fn) &&
			      a->regime == b->regime, "key %zu", i);
		CHECK(same_quantity(&a->speed, &b->speed), "speed %zu", i);
		for (int k = 0; k < PMM_MASS_COUNT; k++)
			CHECK(same_quantity(&a->mass[k], &b->mass[k]), "mass %d", k);
		for (int eq = 0; eq < PMM_EQ_COUNT; eq++) {
			CHECK(a->ncoef[eq] == b->ncoef[eq], "ncoef");
			for (size_t k = 0; k < a->ncoef[eq] && k < b->ncoef[eq]; k++) {
				const pmm_coef *p = &a->coef[eq][k], *q = &b->coef[eq][k];
				CHECK(pmm_term_equal(&p->term, &q->term) &&
					      same_double(p->value, q->value) &&
					      same_double(p->se, q->se) &&
					      same_double(p->t, q->t) &&
					      p->source == q->source &&
					      same_text(p->note, q->note),
				      "coefficient %zu of %c in condition %zu: %.17g vs %.17g",
				      k, "XYN"[eq], i, p->value, q->value);
			}
		}
	}
}

static char *slurp(const char *path)
{
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return NULL;
	static char buf[1 << 16];
	size_t n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = '\0';
	fclose(fp);
	char *s = malloc(n + 1);
	if (s)
		memcpy(s, buf, n + 1);
	return s;
}

static void test_round_trip(void)
{
	char p1[128], p2[128];
	snprintf(p1, sizeof p1, "%s/a.csv", tmpdir);
	snprintf(p2, sizeof p2, "%s/b.csv", tmpdir);
	pmm_model *m = build_model();
	pmm_error err = {0};
	CHECK(pmm_model_write(m, p1, &err) == PMM_OK, "write: %s", err.text);
	pmm_model *r = load(p1);
	if (r) {
		compare_models(m, r);
		CHECK(pmm_model_write(r, p2, &err) == PMM_OK, "write again");
		char *t1 = slurp(p1), *t2 = slurp(p2);
		CHECK(t1 && t2 && strcmp(t1, t2) == 0, "write-read-write is stable");
		free(t1);
		free(t2);
	}
	pmm_model_free(r);
	pmm_model_free(m);

	/* The reference files survive a write/read too. */
	m = load(REF_DIR "esso-osaka-labelled.csv");
	if (m && pmm_model_write(m, p1, &err) == PMM_OK) {
		r = load(p1);
		if (r)
			compare_models(m, r);
		pmm_model_free(r);
	}
	pmm_model_free(m);
	CHECK(pmm_model_write(NULL, p1, NULL) == PMM_EINVAL, "write NULL");
	pmm_model *e = pmm_model_new();
	CHECK(pmm_model_write(e, "/nonexistent-dir/x.csv", &err) == PMM_EIO,
	      "write to a missing folder");
	pmm_model_free(e);
}

/* ---- bad files ---- */

#define HEADER "record,h/T,Fn,regime,name,value,std_error,t_ratio,source,note\n"
#define COND "condition,1.5,0.0655,ahead,U0,0.5848,,,measured,\n"
#define MASS_M "mass,1.5,0.0655,ahead,m,0.018,,,measured,\n"
#define MASS_IZ "mass,1.5,0.0655,ahead,Iz,0.0011,,,assumed,\n"
#define MASS_XG "mass,1.5,0.0655,ahead,xG,0,,,assumed,\n"
/* A good prefix: lines 1-6. */
#define GOOD "# a model\n" HEADER COND MASS_M MASS_IZ MASS_XG

static int write_text(const char *name, const char *text, char *path,
		      size_t size)
{
	snprintf(path, size, "%s/%s", tmpdir, name);
	return test_write_text(path, text);
}

static void check_bad(const char *name, const char *text, int code,
		      long line, long column, const char *fragment)
{
	char path[128];
	if (write_text(name, text, path, sizeof path) != 0) {
		CHECK(0, "cannot write %s", path);
		return;
	}
	pmm_model *m = (pmm_model *)&m;
	pmm_error err = {0};
	int st = pmm_model_read(path, &m, &err);
	CHECK(st == code, "%s: status %d, want %d (%s)", name, st, code, err.text);
	CHECK(m == NULL, "%s: no model on failure", name);
	CHECK(err.code == code && err.line == line && err.column == column,
	      "%s: %d at %ld:%ld, want %d at %ld:%ld (%s)", name, err.code,
	      err.line, err.column, code, line, column, err.text);
	CHECK(strstr(err.text, fragment) != NULL, "%s: \"%s\" lacks \"%s\"",
	      name, err.text, fragment);
	CHECK(strcmp(err.file, path) == 0, "%s: file %s", name, err.file);
	pmm_model_free(m);
}

static void test_bad_files(void)
{
	check_bad("unknown-term.csv", GOOD "Y,1.5,0.0655,ahead,vx,1,,,,\n",
		  PMM_EPARSE, 7, 5, "character 2");
	check_bad("duplicate-term.csv",
		  GOOD "Y,1.5,0.0655,ahead,vvr,1,,,,\nN,1.5,0.0655,ahead,vvr,1,,,,\n"
		       "Y,1.5,0.0655,ahead,rvv,2,,,,\n",
		  PMM_EDATA, 9, 5, "first at line 7");
	check_bad("missing-mass.csv", "# a model\n" HEADER COND MASS_M MASS_XG,
		  PMM_EDATA, 3, 0, "lacks the mass property Iz");
	check_bad("condition-twice.csv", GOOD COND, PMM_EDATA, 7, 2,
		  "given twice (first at line 3)");
	check_bad("mass-twice.csv", GOOD MASS_IZ, PMM_EDATA, 7, 5,
		  "given twice");
	check_bad("text-in-value.csv", GOOD "Y,1.5,0.0655,ahead,v,abc,,,,\n",
		  PMM_EPARSE, 7, 6, "expected a number");
	check_bad("text-in-se.csv", GOOD "Y,1.5,0.0655,ahead,v,1,0.1x,,,\n",
		  PMM_EPARSE, 7, 7, "std_error");
	check_bad("text-in-key.csv", GOOD "Y,1.5a,0.0655,ahead,v,1,,,,\n",
		  PMM_EPARSE, 7, 2, "h/T");
	check_bad("empty-value.csv", GOOD "Y,1.5,0.0655,ahead,v,,,,,\n",
		  PMM_EPARSE, 7, 6, "empty field");
	check_bad("ragged-short.csv", GOOD "Y,1.5,0.0655,ahead,v,1,,,\n",
		  PMM_EPARSE, 7, 10, "ragged");
	check_bad("ragged-long.csv", GOOD "Y,1.5,0.0655,ahead,v,1,,,,,\n",
		  PMM_EPARSE, 7, 11, "ragged");
	check_bad("nan.csv", GOOD "Y,1.5,0.0655,ahead,v,nan,,,,\n", PMM_EDATA,
		  7, 6, "NaN");
	check_bad("inf-t.csv", GOOD "Y,1.5,0.0655,ahead,v,1,0.1,-inf,,\n",
		  PMM_EDATA, 7, 8, "infinite");
	check_bad("overflow.csv", GOOD "Y,1.5,0.0655,ahead,v,1e999,,,,\n",
		  PMM_EDATA, 7, 6, "overflows");
	check_bad("undeclared.csv", GOOD "Y,1.2,0.0655,ahead,v,1,,,,\n",
		  PMM_EDATA, 7, 2, "no condition row declares");
	check_bad("mass-first.csv", "# a model\n" HEADER MASS_M COND,
		  PMM_EDATA, 3, 2, "no condition row declares");
	check_bad("bad-regime.csv", GOOD "Y,1.5,0.0655,sideways,v,1,,,,\n",
		  PMM_EPARSE, 7, 4, "ahead or astern");
	check_bad("bad-record.csv", GOOD "Z,1.5,0.0655,ahead,v,1,,,,\n",
		  PMM_EPARSE, 7, 1, "record");
	check_bad("bad-source.csv", GOOD "Y,1.5,0.0655,ahead,v,1,,,guessed,\n",
		  PMM_EPARSE, 7, 9, "source");
	check_bad("mass-source.csv",
		  "# a model\n" HEADER COND "mass,1.5,0.0655,ahead,m,0.018,,,given,\n",
		  PMM_EPARSE, 4, 9, "measured or assumed");
	check_bad("bad-mass-name.csv", GOOD "mass,1.5,0.0655,ahead,mass,1,,,measured,\n",
		  PMM_EPARSE, 7, 5, "m, Iz or xG");
	check_bad("bad-header.csv",
		  "record,h/T,Fn,regime,name,value,se,t_ratio,source,note\n",
		  PMM_EPARSE, 1, 7, "unknown column \"se\"");
	check_bad("missing-column.csv",
		  "record,h/T,Fn,regime,name,value,std_error,t_ratio,source\n",
		  PMM_EPARSE, 1, 0, "\"note\" missing");
	check_bad("no-header.csv", "# only a comment\n\n", PMM_EPARSE, 2, 0,
		  "no header row");
	check_bad("open-quote.csv", GOOD "Y,1.5,0.0655,ahead,v,1,,,,\"open\n",
		  PMM_EPARSE, 7, 10, "not closed");
	check_bad("stray-quote.csv", GOOD "Y,1.5,0.0655,ahead,v,1,,,,a\"b\n",
		  PMM_EPARSE, 7, 10, "malformed CSV");
	check_bad("blank-lines.csv", GOOD "\n\r\n   \n# c\nY,1.5,0.0655,ahead,v,x,,,,\n",
		  PMM_EPARSE, 11, 6, "expected a number");
	check_bad("ship-twice.csv",
		  HEADER "ship,,,,Lpp,8.125,,,,\nship,,,,Lpp,8,,,,\n",
		  PMM_EDATA, 3, 5, "first at line 2");
	check_bad("ship-key.csv", HEADER "ship,1.5,,,Lpp,8.125,,,,\n",
		  PMM_EPARSE, 2, 2, "empty field");
	check_bad("negative-depth.csv", HEADER "condition,-1,0.0655,ahead,U0,,,,,\n",
		  PMM_EDATA, 2, 2, "positive");
	check_bad("condition-name.csv", HEADER "condition,1.5,0.0655,ahead,V,,,,,\n",
		  PMM_EPARSE, 2, 5, "U0");

	pmm_model *m = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read("/nonexistent/model.csv", &m, &err) == PMM_EIO &&
		      !m, "missing file");
	CHECK(pmm_model_read(NULL, &m, &err) == PMM_EINVAL, "NULL path");
}

/* Files a spreadsheet may produce: CRLF, a byte order mark, permuted
 * columns, blank lines, spaces around unquoted fields, no final newline. */
static void test_tolerated_files(void)
{
	char path[128];
	write_text("crlf.csv",
		   "\xef\xbb\xbfrecord,h/T,Fn,regime,name,value,std_error,t_ratio,source,note\r\n"
		   "condition,1.5,0.0655,ahead,U0,,,,,\r\n\r\n"
		   "mass,1.5,0.0655,ahead,m,0.018,,,measured,\r\n"
		   "mass,1.5,0.0655,ahead,Iz,0.0011,,,assumed,\r\n"
		   "mass,1.5,0.0655,ahead,xG,0,,,assumed,\r\n"
		   "Y, 1.5 ,0.0655,ahead, v|v| ,-0.19,0.01,-19,fitted,\"x, y\"",
		   path, sizeof path);
	pmm_model *m = load(path);
	if (m) {
		CHECK_REL(get(m, 0, PMM_EQ_Y, "v|v|"), -0.19, 1e-15);
		CHECK(isnan(pmm_model_condition(m, 0)->speed.value), "U0 unknown");
		const pmm_coef *c = &pmm_model_condition(m, 0)->coef[PMM_EQ_Y][0];
		CHECK(c->se == 0.01 && c->t == -19 && c->source == PMM_SOURCE_FITTED &&
			      strcmp(c->note, "x, y") == 0 && c->line == 7,
		      "statistics, note and line of the coefficient");
	}
	pmm_model_free(m);
	write_text("permuted.csv",
		   "name,value,record,h/T,Fn,regime,note,source,t_ratio,std_error\n"
		   "U0,0.5,condition,1.5,0.0655,astern,,,,\n"
		   "m,0.018,mass,1.5,0.0655,astern,,measured,,\n"
		   "Iz,0.0011,mass,1.5,0.0655,astern,,assumed,,\n"
		   "xG,0,mass,1.5,0.0655,astern,,assumed,,\n"
		   "nn,-3e-4,X,1.5,0.0655,astern,,given,,\n",
		   path, sizeof path);
	m = load(path);
	if (m) {
		size_t i = find(m, 1.5, 0.0655, PMM_REGIME_ASTERN);
		CHECK_REL(get(m, i, PMM_EQ_X, "nn"), -3e-4, 1e-15);
		size_t count = 0;
		pmm_model_issue is[4];
		pmm_model_check(m, is, 4, &count);
		CHECK(count == 1 && is[0].kind == PMM_ISSUE_OVERLAY,
		      "astern without ahead: %zu issues", count);
	}
	pmm_model_free(m);
}

/* Parity breaches are accepted on read and reported by the check. */
static void test_check(void)
{
	char path[128];
	write_text("parity.csv",
		   GOOD "X,1.5,0.0655,ahead,v,1e-3,,,,\n"
		        "Y,1.5,0.0655,ahead,vv,1e-3,,,,\n"
		        "Y,1.5,0.0655,ahead,v,-0.03,0.001,-30,fitted,\n"
		        "N,1.5,0.0655,ahead,r,-0.003,0.001,-2,fitted,\n"
		        "N,1.5,0.0655,ahead,v.v.v.,1e-4,,,,\n",
		   path, sizeof path);
	pmm_model *m = load(path);
	if (!m)
		return;
	pmm_model_issue is[8];
	size_t count = 0;
	CHECK(pmm_model_check(m, is, 8, &count) == PMM_OK, "check");
	CHECK(count == 4, "4 issues, got %zu", count);
	if (count == 4) {
		CHECK(is[0].kind == PMM_ISSUE_PARITY && is[0].line == 7 &&
			      is[0].equation == PMM_EQ_X &&
			      strstr(is[0].text, "X'v") != NULL,
		      "X'v: %s", is[0].text);
		CHECK(is[1].kind == PMM_ISSUE_PARITY && is[1].line == 8,
		      "Y'vv: %s", is[1].text);
		CHECK(is[2].kind == PMM_ISSUE_TRATIO && is[2].line == 10,
		      "t ratio: %s", is[2].text);
		CHECK(is[3].kind == PMM_ISSUE_ACCEL && is[3].line == 11,
		      "v.v.v.: %s", is[3].text);
	}
	size_t few = 0;
	pmm_model_check(m, is, 1, &few);
	CHECK(few == 4, "the count is the total even when cap is smaller");
	pmm_model_compiled *c = NULL;
	if (pmm_model_compile(m, 0, PMM_MODEL_NO_OVERLAY, &c) == PMM_OK) {
		double f[3], a[3][3];
		CHECK(pmm_model_eval_split(c, &state1, f, a) == PMM_EDATA,
		      "nonlinear acceleration term refused by the split");
	}
	pmm_model_compiled_free(c);
	pmm_model_free(m);
}

/* The API's own failure paths. */
static void test_api(void)
{
	pmm_model *m = pmm_model_new();
	size_t i = 7, j = 7;
	CHECK(pmm_model_add_condition(m, 1.5, 0.0655, PMM_REGIME_AHEAD, &i) == PMM_OK, "add");
	CHECK(pmm_model_add_condition(m, 1.5, 0.0655, PMM_REGIME_AHEAD, &j) == PMM_EDATA &&
		      j == i, "add twice names the first");
	CHECK(pmm_model_add_condition(m, 1.5, 0.0655, PMM_REGIME_ASTERN, &j) == PMM_OK &&
		      j == 1, "same depth, other regime");
	CHECK(pmm_model_add_condition(m, 0, 0.0655, PMM_REGIME_AHEAD, NULL) == PMM_EINVAL, "h/T 0");
	CHECK(pmm_model_add_condition(m, 1.5, NAN, PMM_REGIME_AHEAD, NULL) == PMM_EINVAL, "Fn NaN");
	CHECK(pmm_model_add_condition(m, 1.5, 0.1, 5, NULL) == PMM_EINVAL, "regime");
	CHECK(pmm_model_set(m, i, PMM_EQ_Y, "v", -0.02, PMM_SOURCE_GIVEN) == PMM_OK, "set v");
	CHECK(pmm_model_set(m, i, PMM_EQ_Y, "r", 0.008, PMM_SOURCE_GIVEN) == PMM_OK, "set r");
	CHECK(pmm_model_set(m, i, PMM_EQ_Y, "v", -0.03, PMM_SOURCE_GIVEN) == PMM_OK, "replace v");
	CHECK(pmm_model_condition(m, i)->ncoef[PMM_EQ_Y] == 2, "replaced, not appended");
	CHECK(get(m, i, PMM_EQ_Y, "v") == -0.03, "new value");
	CHECK(pmm_model_set(m, i, PMM_EQ_Y, "vx", 1, 0) == PMM_EPARSE, "bad term");
	CHECK(pmm_model_set(m, i, PMM_EQ_Y, "v", NAN, 0) == PMM_EINVAL, "NaN value");
	CHECK(pmm_model_set(m, i, 3, "v", 1, 0) == PMM_EINVAL, "bad equation");
	CHECK(pmm_model_set(m, 9, PMM_EQ_Y, "v", 1, 0) == PMM_EINVAL, "bad condition");
	pmm_term v;
	pmm_term_parse("v", &v, NULL);
	CHECK(pmm_model_remove_coef(m, i, PMM_EQ_Y, &v) == PMM_OK, "remove");
	CHECK(pmm_model_remove_coef(m, i, PMM_EQ_Y, &v) == PMM_ENOTFOUND, "remove twice");
	double x = 1;
	CHECK(pmm_model_get(m, i, PMM_EQ_Y, "v", &x) == PMM_ENOTFOUND && x == 0, "gone");
	CHECK(get(m, i, PMM_EQ_Y, "r") == 0.008, "r kept");
	CHECK(pmm_model_set_speed(m, i, -1, 0, NULL, 0) == PMM_EINVAL, "U0 < 0");
	CHECK(pmm_model_set_speed(m, i, 1, 0, "two\nlines", 0) == PMM_EINVAL, "note with a line break");
	CHECK(pmm_model_set_mass(m, i, 3, 1, 0, NULL, 0) == PMM_EINVAL, "mass index");
	CHECK(pmm_model_set_ship(m, PMM_SHIP_RHO, 0, 0, NULL, 0) == PMM_EINVAL, "rho 0");
	CHECK(pmm_model_ship(m, 5) == NULL, "ship index");
	CHECK(pmm_model_condition(m, 5) == NULL, "condition index");
	size_t k;
	CHECK(pmm_model_find(m, 1.5, 0.0656, PMM_REGIME_AHEAD, 0, &k) == PMM_ENOTFOUND, "exact");
	CHECK(pmm_model_find(m, 1.5, 0.0656, PMM_REGIME_AHEAD, 1e-3, &k) == PMM_OK && k == i, "near");
	size_t count;
	pmm_model_check(m, NULL, 0, &count);
	CHECK(count == 6, "both conditions lack 3 mass properties: %zu", count);
	pmm_model_free(m);
	pmm_model_free(NULL);
	pmm_model_compiled_free(NULL);
}

int main(void)
{
	static check_step *const steps[] = {test_reference_values, test_reference_exchanged,
					    test_eval_equation_5, test_eval_matches_terms, test_overlay,
					    test_round_trip, test_bad_files, test_tolerated_files,
					    test_check, test_api};
	return test_tmpdir_main(tmpdir, sizeof tmpdir, "model", CHECK_STEPS(steps));
}
