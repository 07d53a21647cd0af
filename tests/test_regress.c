/* The least-squares module against closed forms and independent refits:
 * the straight line (textbook SE, leverage and R^2 formulas), R's
 * summary.lm conventions with and without an intercept (reference-notes
 * §2), PRESS against explicit leave-one-out refits, VIF against
 * 1/(1 - R_j^2) of the auxiliary regression, a collinear design whose
 * aliased column must be named with its combination, refusals (n <= p,
 * bad arguments), the saturated case, dense versus sparse agreement (also
 * on a design tall enough for the sparse engine's blocked factorization,
 * full rank and rank deficient), and the RSS workspace against full fits. */
#include "check.h"

#include <pmm/regress.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Deterministic noise in [-0.5, 0.5): a 64-bit LCG, its state passed in. */
static double noise(uint64_t *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*s >> 11) / 9007199254740992.0 - 0.5;
}

static pmm_regress_input input(size_t n, size_t p, const double *X,
			       const double *y, int intercept)
{
	pmm_regress_input in = {.n = n, .p = p, .X = X, .y = y, .has_intercept = intercept,
				.intercept_col = 0};
	return in;
}

/* y = 2 + 3x + e on x = 1..10: every statistic has a closed form. */
static void test_straight_line(void)
{
	enum { N = 10 };
	double X[2 * N], y[N], x[N];
	uint64_t s = 1;
	for (int i = 0; i < N; i++) {
		x[i] = i + 1;
		X[2 * i] = 1.0;
		X[2 * i + 1] = x[i];
		y[i] = 2.0 + 3.0 * x[i] + noise(&s);
	}
	double xbar = 5.5, ybar = 0, sxx = 0, sxy = 0, syy = 0;
	for (int i = 0; i < N; i++)
		ybar += y[i] / N;
	for (int i = 0; i < N; i++) {
		sxx += (x[i] - xbar) * (x[i] - xbar);
		sxy += (x[i] - xbar) * (y[i] - ybar);
		syy += (y[i] - ybar) * (y[i] - ybar);
	}
	double b1 = sxy / sxx, b0 = ybar - b1 * xbar;
	double rss = syy - sxy * sxy / sxx, s2 = rss / (N - 2);

	pmm_regress_input in = input(N, 2, X, y, 1);
	const char *names[] = {"0", "v"};
	in.names = names;
	pmm_regress_result *r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_OK, "line fit");
	if (!r)
		return;
	CHECK(strcmp(r->coef[1].name, "v") == 0, "name %s", r->coef[1].name);
	CHECK_REL(r->coef[0].value, b0, 1e-12);
	CHECK_REL(r->coef[1].value, b1, 1e-12);
	CHECK_REL(r->coef[1].se, sqrt(s2 / sxx), 1e-10);
	CHECK_REL(r->coef[0].se, sqrt(s2 * (1.0 / N + xbar * xbar / sxx)), 1e-10);
	CHECK_REL(r->rss, rss, 1e-10);
	CHECK_REL(r->r2, sxy * sxy / (sxx * syy), 1e-12);
	CHECK_REL(r->adj_r2, 1 - (1 - r->r2) * (N - 1) / (N - 2), 1e-12);
	CHECK_REL(r->r, sqrt(r->r2), 1e-14);
	CHECK_REL(r->f, r->coef[1].t * r->coef[1].t, 1e-10); /* F = t^2 */
	CHECK(r->f_df1 == 1 && r->f_df2 == 8, "df %g %g", r->f_df1, r->f_df2);
	CHECK_REL(r->t_crit, 2.306004135204166, 1e-9);  /* t_0.975,8 */
	CHECK_REL(r->f_crit, 5.317655071578714, 1e-9);  /* F_0.95;1,8 */
	CHECK_REL(r->f_crit, r->t_crit * r->t_crit, 1e-9);
	CHECK_REL(r->coef[1].ci_high - r->coef[1].value, r->t_crit * r->coef[1].se, 1e-12);
	CHECK_REL(r->aic, N * log(rss / N) + 2 * 2, 1e-10);
	CHECK_REL(r->bic, N * log(rss / N) + 2 * log(N), 1e-10);
	CHECK(r->convention == PMM_REGRESS_CENTRED, "centred");
	double press = 0;
	for (int i = 0; i < N; i++) {
		double h = 1.0 / N + (x[i] - xbar) * (x[i] - xbar) / sxx;
		CHECK_NEAR(r->leverage[i], h, 1e-13);
		double e = y[i] - b0 - b1 * x[i];
		CHECK_NEAR(r->resid[i], e, 1e-12);
		press += pow(e / (1 - h), 2);
	}
	CHECK_REL(r->press, press, 1e-10);
	CHECK(r->coef[1].p_value < 1e-10 && r->coef[1].p_value >= 0, "p %g", r->coef[1].p_value);
	CHECK_NEAR(r->coef[1].vif, 1.0, 1e-12); /* one regressor */
	CHECK(isnan(r->coef[0].vif), "intercept VIF is not defined");
	CHECK(r->warnings == 0, "warnings %#x", r->warnings);
	pmm_regress_result_free(r);
}

/* NoInt1 (NIST): without an intercept R^2, adj R^2 and F are uncentred;
 * with one the same data give the centred figures. */
static void test_conventions(void)
{
	enum { N = 11 };
	double x[N], y[N], X2[2 * N];
	for (int i = 0; i < N; i++) {
		x[i] = 60 + i;
		y[i] = 130 + i;
		X2[2 * i] = 1;
		X2[2 * i + 1] = x[i];
	}
	pmm_regress_input in = input(N, 1, x, y, 0);
	pmm_regress_result *r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_OK, "noint fit");
	if (r) {
		CHECK(r->convention == PMM_REGRESS_UNCENTRED, "uncentred");
		CHECK_REL(r->r2, 0.999365492298663, 1e-12);
		CHECK_REL(r->f, 15750.25, 1e-10);
		CHECK(r->df_model == 1 && r->f_df1 == 1 && r->f_df2 == 10, "df");
		CHECK_REL(r->adj_r2, 1 - (1 - r->r2) * N / (N - 1.0), 1e-12);
		CHECK_REL(r->tss, 200457.727272727 + 127.272727272727, 1e-12);
		CHECK(r->warnings & PMM_REGRESS_WARN_UNCENTRED_VIF, "uncentred VIF flagged");
		CHECK_NEAR(r->coef[0].vif, 1.0, 1e-12);
	}
	pmm_regress_result_free(r);
	/* y = 70 + x exactly with an intercept: centred R^2 = 1, and the
	 * uncentred formula would not be 1 - RSS/sum(y^2) */
	in = input(N, 2, X2, y, 1);
	r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_OK, "int fit");
	if (r) {
		CHECK(r->convention == PMM_REGRESS_CENTRED, "centred");
		CHECK_NEAR(r->r2, 1.0, 1e-12);
		CHECK_REL(r->tss, 110.0, 1e-12);
		CHECK(r->df_model == 1, "df_model %zu", r->df_model);
		CHECK(r->f > 1e20, "exact fit F %g", r->f);
		CHECK(r->coef[1].p_value == 0.0, "p %g", r->coef[1].p_value);
	}
	pmm_regress_result_free(r);
}

/* A design n x 5 with intercept and correlated regressors. */
static void make_design(size_t n, double *X, double *y, uint64_t seed)
{
	uint64_t s = seed;
	for (size_t i = 0; i < n; i++) {
		double a = noise(&s), b = noise(&s), c = noise(&s);
		double *row = X + i * 5;
		row[0] = 1;
		row[1] = a;
		row[2] = 0.8 * a + 0.3 * b;
		row[3] = b * b * b;
		row[4] = c + 0.5 * a * b;
		y[i] = 1 + 2 * row[1] - row[2] + 0.5 * row[3] + 3 * row[4] + 0.1 * noise(&s);
	}
}

/* PRESS = sum of squared leave-one-out prediction errors: refit n times. */
static void test_press(void)
{
	enum { N = 30, P = 5 };
	double X[N * P], y[N], Xl[(N - 1) * P], yl[N - 1];
	make_design(N, X, y, 7);
	pmm_regress_input in = input(N, P, X, y, 1);
	pmm_regress_result *r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_OK, "fit");
	if (!r)
		return;
	double press = 0;
	for (size_t out = 0; out < N; out++) {
		size_t m = 0;
		for (size_t i = 0; i < N; i++) {
			if (i == out)
				continue;
			memcpy(Xl + m * P, X + i * P, P * sizeof *X);
			yl[m++] = y[i];
		}
		pmm_regress_input li = input(N - 1, P, Xl, yl, 1);
		pmm_regress_result *lr = NULL;
		CHECK(pmm_regress_dense(&li, &lr, NULL) == PMM_OK, "loo %zu", out);
		if (!lr)
			continue;
		double pred = 0;
		for (size_t j = 0; j < P; j++)
			pred += X[out * P + j] * lr->coef[j].value;
		press += (y[out] - pred) * (y[out] - pred);
		pmm_regress_result_free(lr);
	}
	CHECK_REL(r->press, press, 1e-9);
	pmm_regress_result_free(r);
}

/* VIF_j = 1/(1 - R_j^2), R_j^2 of x_j on the other columns (centred with
 * an intercept, uncentred without). */
static void test_vif(int intercept)
{
	enum { N = 40, P = 5 };
	double X[N * P], y[N], A[N * (P - 1)], xj[N];
	make_design(N, X, y, 11);
	size_t first = intercept ? 1 : 0, p = intercept ? P : P - 1;
	double Xu[N * P];
	for (size_t i = 0; i < N; i++)
		for (size_t j = 0; j < p; j++)
			Xu[i * p + j] = X[i * P + j + (intercept ? 0 : 1)];
	pmm_regress_input in = input(N, p, Xu, y, intercept);
	pmm_regress_result *r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_OK, "fit");
	if (!r)
		return;
	for (size_t j = first; j < p; j++) {
		size_t q = 0;
		for (size_t i = 0; i < N; i++) {
			size_t c = 0;
			for (size_t k = 0; k < p; k++)
				if (k != j)
					A[i * (p - 1) + c++] = Xu[i * p + k];
			xj[i] = Xu[i * p + j];
		}
		q = p - 1;
		pmm_regress_input ai = input(N, q, A, xj, intercept);
		pmm_regress_result *ar = NULL;
		CHECK(pmm_regress_dense(&ai, &ar, NULL) == PMM_OK, "aux %zu", j);
		if (!ar)
			continue;
		CHECK_REL(r->coef[j].vif, 1.0 / (1.0 - ar->r2), 1e-9);
		pmm_regress_result_free(ar);
	}
	if (intercept)
		CHECK(r->coef[2].vif > 3, "x1 and x2 are correlated: VIF %g", r->coef[2].vif);
	pmm_regress_result_free(r);
}

/* x3 = x1 + 2 x2 exactly: rank 4 of 5, one aliased column named with its
 * combination, the rest fitted as without it; both engines. */
static void test_collinear(int sparse)
{
	enum { N = 25, P = 5 };
	double X[N * P], y[N], X4[N * 4];
	uint64_t s = 3;
	for (size_t i = 0; i < N; i++) {
		double a = noise(&s), b = noise(&s), c = noise(&s);
		double *row = X + i * P;
		row[0] = 1; row[1] = a; row[2] = b; row[3] = a + 2 * b; row[4] = c;
		y[i] = 1 + a - b + c + 0.01 * noise(&s);
		X4[i * 4] = 1; X4[i * 4 + 1] = a; X4[i * 4 + 2] = b; X4[i * 4 + 3] = c;
	}
	const char *names[] = {"0", "v", "r", "vr", "d"};
	pmm_regress_input in = input(N, P, X, y, 1);
	in.names = names;
	pmm_regress_csc *A = NULL;
	pmm_regress_csc_from_dense(X, N, P, &A);
	in.A = A;
	pmm_regress_result *r = NULL;
	pmm_error err = {0};
	int st = sparse ? pmm_regress_sparse(&in, &r, &err) : pmm_regress_dense(&in, &r, &err);
	CHECK(st == PMM_ESINGULAR, "collinear: status %d", st);
	CHECK(r != NULL, "result describes the problem");
	if (!r) {
		pmm_regress_csc_free(A);
		return;
	}
	CHECK(r->status == PMM_ESINGULAR && r->rank == 4 && r->n_aliased == 1,
	      "rank %zu aliased %zu", r->rank, r->n_aliased);
	CHECK(r->warnings & PMM_REGRESS_WARN_ALIASED, "flag");
	CHECK(r->df_resid == N - 4, "df %zu", r->df_resid);
	if (r->n_aliased == 1) {
		size_t j = r->aliased[0];
		CHECK(j >= 1 && j <= 3, "aliased column %zu is one of v, r, vr", j);
		CHECK(r->coef[j].aliased && r->coef[j].value == 0 && isnan(r->coef[j].se),
		      "aliased coefficient marked");
		/* the combination reproduces the column */
		double worst = 0;
		for (size_t i = 0; i < N; i++) {
			double v = 0;
			for (size_t k = 0; k < P; k++)
				v += r->alias_comb[k] * X[i * P + k];
			worst = fmax(worst, fabs(v - X[i * P + j]));
		}
		CHECK(worst < 1e-12, "combination error %g", worst);
		CHECK(fabs(r->alias_comb[0]) < 1e-12 && fabs(r->alias_comb[4]) < 1e-12,
		      "no dependence on the constant or d");
		char buf[256];
		size_t need = pmm_regress_aliased_text(r, buf, sizeof buf);
		CHECK(need > 0 && need < sizeof buf && strstr(buf, names[j]) == buf,
		      "text: %s", buf);
		CHECK(strstr(buf, "0*") == NULL && strstr(buf, "d") == NULL, "text: %s", buf);
		char tiny[4];
		CHECK(pmm_regress_aliased_text(r, tiny, sizeof tiny) == need &&
		      strlen(tiny) == 3, "truncation");
		printf("collinear (%s): %s", sparse ? "sparse" : "dense", buf);
	}
	/* the estimable part is the fit without the aliased column */
	pmm_regress_input i4 = input(N, 4, X4, y, 1);
	pmm_regress_result *r4 = NULL;
	CHECK(pmm_regress_dense(&i4, &r4, NULL) == PMM_OK, "reduced fit");
	if (r4) {
		CHECK_REL(r->rss, r4->rss, 1e-9);
		CHECK_REL(r->s, r4->s, 1e-9);
		CHECK_REL(r->coef[4].value, r4->coef[3].value, 1e-9);
		CHECK_REL(r->coef[4].se, r4->coef[3].se, 1e-9);
		CHECK_REL(r->r2, r4->r2, 1e-12);
	}
	CHECK(r->cond > 1e12, "cond %g", r->cond);
	pmm_regress_result_free(r4);
	pmm_regress_result_free(r);
	pmm_regress_csc_free(A);
}

/* Fits in by both engines, dense (*d) and sparse (*sp), the sparse one on
 * X (in->n x in->p) as a new CSC matrix *A; each step a check, what the
 * suffix of its message. */
static void both_engines(pmm_regress_input *in, const double *X, pmm_regress_csc **A, pmm_regress_result **d,
			 pmm_regress_result **sp, const char *what)
{
	CHECK(pmm_regress_csc_from_dense(X, in->n, in->p, A) == PMM_OK, "csc");
	in->A = *A;
	CHECK(pmm_regress_dense(in, d, NULL) == PMM_OK, "dense%s", what);
	CHECK(pmm_regress_sparse(in, sp, NULL) == PMM_OK, "sparse%s", what);
}

/* The n x 3 design [1, 0, i] with y = i^2 (its middle column zero), as an
 * input with an intercept. */
static pmm_regress_input zero_column_design(int n, double *X, double *y)
{
	for (int i = 0; i < n; i++) {
		X[3 * i] = 1;
		X[3 * i + 1] = 0;
		X[3 * i + 2] = i;
		y[i] = i * i;
	}
	return input((size_t)n, 3, X, y, 1);
}

/* A zero column is aliased, not a crash. */
static void test_zero_column(void)
{
	enum { N = 8 };
	double X[N * 3], y[N];
	pmm_regress_input in = zero_column_design(N, X, y);
	pmm_regress_result *r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_ESINGULAR, "zero column");
	if (r) {
		CHECK(r->n_aliased == 1 && r->aliased[0] == 1, "x2 aliased");
		char buf[128];
		pmm_regress_aliased_text(r, buf, sizeof buf);
		CHECK(strstr(buf, "zero column") != NULL, "%s", buf);
	}
	pmm_regress_result_free(r);
}

/* n <= p refused with a text; n == p allowed on request, saturated. */
static void test_refusals(void)
{
	double X[9] = {1, 1, 2, 1, 2, 3, 1, 3, 5}, y[3] = {1, 2, 4};
	pmm_regress_input in = input(3, 3, X, y, 1);
	pmm_regress_result *r = (pmm_regress_result *)&in; /* must be reset */
	pmm_error err = {0};
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EDATA && r == NULL, "n == p refused");
	CHECK(strstr(err.text, "n > p") != NULL, "text: %s", err.text);
	in.n = 2;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EDATA, "n < p refused");
	in.n = 3;
	in.flags = PMM_REGRESS_ALLOW_SATURATED;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_OK, "saturated allowed: %s", err.text);
	if (r) {
		CHECK(r->saturated && r->df_resid == 0, "saturated");
		CHECK(r->warnings & PMM_REGRESS_WARN_SATURATED, "flag");
		CHECK(isnan(r->s) && isnan(r->t_crit) && isnan(r->f_crit) &&
		      isnan(r->coef[1].se) && isnan(r->adj_r2), "undefined is NaN by design");
		CHECK_NEAR(r->r2, 1.0, 1e-12);
		CHECK_NEAR(r->coef[0].value + r->coef[1].value + 2 * r->coef[2].value, 1.0, 1e-12);
		CHECK(r->press == INFINITY && (r->warnings & PMM_REGRESS_WARN_LEVERAGE), "PRESS");
	}
	pmm_regress_result_free(r);
	in.flags = 0;
	/* bad arguments */
	CHECK(pmm_regress_dense(NULL, &r, &err) == PMM_EINVAL, "NULL input");
	CHECK(pmm_regress_dense(&in, NULL, &err) == PMM_EINVAL, "NULL out");
	double X2[8] = {1, 1, 1, 2, 1, 3, 1, 4}, y2[4] = {1, 2, 3, 5};
	in = input(4, 2, X2, y2, 1);
	in.intercept_col = 2;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EINVAL, "intercept col");
	in.intercept_col = 1;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EDATA, "intercept not constant: %s", err.text);
	in.intercept_col = 0;
	in.alpha = 1.5;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EINVAL, "alpha");
	in.alpha = 0;
	y2[2] = NAN;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EDATA, "NaN y");
	y2[2] = 3;
	X2[3] = INFINITY;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EDATA, "inf X");
	X2[3] = 2;
	in.X = NULL;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_EINVAL, "NULL X");
	CHECK(pmm_regress_sparse(&in, &r, &err) == PMM_EINVAL, "NULL A");
	/* malformed CSC: unsorted rows */
	long cp[3] = {0, 4, 8}, ri[8] = {0, 1, 2, 3, 0, 2, 1, 3};
	double v[8] = {1, 1, 1, 1, 1, 3, 2, 4};
	pmm_regress_csc A = {4, 2, cp, ri, v};
	in.A = &A;
	CHECK(pmm_regress_sparse(&in, &r, &err) == PMM_EDATA, "unsorted CSC: %s", err.text);
	ri[5] = 1; ri[6] = 2; v[5] = 2; v[6] = 3;
	CHECK(pmm_regress_sparse(&in, &r, &err) == PMM_OK, "sorted CSC");
	pmm_regress_result_free(r);
	pmm_regress_result_free(NULL);
	pmm_regress_csc_free(NULL);
	pmm_regress_ws_free(NULL);
	/* intercept only: no F */
	in = input(4, 1, X2, y2, 1);
	in.p = 1;
	double ones[4] = {1, 1, 1, 1};
	in.X = ones;
	CHECK(pmm_regress_dense(&in, &r, &err) == PMM_OK, "mean only");
	if (r) {
		CHECK(r->df_model == 0 && isnan(r->f) && r->r2 == 0.0, "no F for a mean");
		CHECK_REL(r->coef[0].value, 2.75, 1e-14);
	}
	pmm_regress_result_free(r);
}

/* Near collinearity warns without failing. */
static void test_warnings(void)
{
	enum { N = 50 };
	double X[N * 3], y[N];
	uint64_t s = 5;
	for (int i = 0; i < N; i++) {
		double a = noise(&s);
		X[3 * i] = 1; X[3 * i + 1] = a; X[3 * i + 2] = a + 1e-3 * noise(&s);
		y[i] = a + noise(&s);
	}
	pmm_regress_input in = input(N, 3, X, y, 1);
	pmm_regress_result *r = NULL;
	CHECK(pmm_regress_dense(&in, &r, NULL) == PMM_OK, "near collinear fits");
	if (r) {
		CHECK(r->warnings & PMM_REGRESS_WARN_VIF, "VIF flag (VIF %g)", r->coef[1].vif);
		CHECK(r->warnings & PMM_REGRESS_WARN_COND, "cond flag (cond %g)", r->cond);
		CHECK(r->rank == 3, "still full rank");
	}
	pmm_regress_result_free(r);
}

/* A stacked two-mode design: dense and sparse engines agree. */
static void test_dense_vs_sparse(void)
{
	enum { N = 300, P = 8 };
	static double X[N * P], y[N];
	uint64_t s = 9;
	for (size_t i = 0; i < N; i++) {
		double *row = X + i * P;
		memset(row, 0, P * sizeof *row);
		row[0] = 1;
		double v = noise(&s), r = noise(&s);
		if (i % 3 == 0) {        /* "pure sway" rows: v terms only */
			row[1] = v; row[2] = v * v * v;
		} else if (i % 3 == 1) { /* "pure yaw" rows: r terms only */
			row[3] = r; row[4] = r * r * r;
		} else {                 /* combined rows */
			row[1] = v; row[3] = r; row[5] = v * r * r; row[6] = v * v * r;
		}
		row[7] = (i % 7 == 0) ? noise(&s) : 0;
		y[i] = 0.1 + row[1] - 2 * row[2] + 0.5 * row[3] + row[5] - row[6] + 0.05 * noise(&s);
	}
	pmm_regress_input in = input(N, P, X, y, 1);
	pmm_regress_csc *A = NULL;
	pmm_regress_result *d = NULL, *sp = NULL;
	both_engines(&in, X, &A, &d, &sp, "");
	if (d && sp) {
		CHECK(sp->method == PMM_REGRESS_SPARSE && d->method == PMM_REGRESS_DENSE, "method");
		for (size_t j = 0; j < P; j++) {
			CHECK_REL(sp->coef[j].value, d->coef[j].value, 1e-11);
			CHECK_REL(sp->coef[j].se, d->coef[j].se, 1e-11);
			if (j > 0) /* the intercept has none */
				CHECK_REL(sp->coef[j].vif, d->coef[j].vif, 1e-11);
			CHECK_REL(sp->coef[j].p_value, d->coef[j].p_value, 1e-8);
		}
		CHECK_REL(sp->rss, d->rss, 1e-11);
		CHECK_REL(sp->r2, d->r2, 1e-13);
		CHECK_REL(sp->f, d->f, 1e-10);
		CHECK_REL(sp->press, d->press, 1e-10);
		CHECK_REL(sp->cond, d->cond, 1e-8);
		CHECK_REL(sp->aic, d->aic, 1e-12);
		double worst = 0;
		for (size_t i = 0; i < N; i++)
			worst = fmax(worst, fabs(sp->leverage[i] - d->leverage[i]));
		CHECK(worst < 1e-13, "leverage difference %g", worst);
	}
	/* without the n-vectors, the same model statistics */
	in.flags = PMM_REGRESS_NO_ROW_VECTORS;
	pmm_regress_result *q = NULL;
	CHECK(pmm_regress_sparse(&in, &q, NULL) == PMM_OK, "sparse, no rows");
	if (q && sp) {
		CHECK(q->resid == NULL && q->leverage == NULL && isnan(q->press), "no rows");
		CHECK_REL(q->rss, sp->rss, 1e-14);
	}
	pmm_regress_result_free(q);
	pmm_regress_result_free(d);
	pmm_regress_result_free(sp);
	pmm_regress_csc_free(A);
}

/* A stacked design tall enough that the sparse engine factors it in
 * several blocks of rows (its front budget is 2^21 doubles: 49 932 rows
 * at 41 columns): modes in blocks of rows, each with the intercept and its
 * own ten terms, so that the first block holds columns that are still all
 * zero. Both engines must agree on everything, refined or not, and on
 * the rank-deficient variant where one term of the last mode is a
 * combination of two others. */
enum { MB_N = 60000, MB_P = 41, MB_MODES = 4 };

/* modes blocks of rows, each with the intercept and its own ten terms;
 * deficient: one term of the last mode is a combination of two others. */
static void stacked_modes(double *X, double *y, size_t n, size_t modes, int deficient,
			  uint64_t s)
{
	size_t p = 1 + 10 * modes;
	memset(X, 0, n * p * sizeof *X);
	for (size_t i = 0; i < n; i++) {
		double *row = X + i * p;
		size_t m = i * modes / n, first = 1 + m * 10;
		row[0] = 1;
		double acc = 0.5;
		for (size_t j = first; j < first + 10; j++) {
			double v = noise(&s);
			row[j] = v + 0.2 * v * v * v;
			acc += row[j] * (double)(j % 4 + 1);
		}
		if (deficient && m == modes - 1)
			row[first + 9] = 2 * row[first] - 0.5 * row[first + 3];
		y[i] = acc + 0.5 * noise(&s); /* a large residual on purpose */
	}
}

static void multiblock_design(double *X, double *y, int deficient)
{
	stacked_modes(X, y, MB_N, MB_MODES, deficient, 21);
}

static void compare_engines(const pmm_regress_result *d,
			    const pmm_regress_result *sp, const char *what);

/* Wider than PMM_TSQR_MAX_P_ (128) columns: the sparse engine factors the
 * blocks of rows by SuiteSparseQR instead of folding them into a dense R
 * (docs/statistics.md, "Engines"), in two blocks (front budget 2^21
 * doubles: 14 768 rows at 141 columns); the dense engine must agree. */
enum { WIDE_N = 30000, WIDE_MODES = 14, WIDE_P = 1 + 10 * WIDE_MODES };

static void test_wide_sparse(void)
{
	double *X = calloc((size_t)WIDE_N * WIDE_P, sizeof *X), *y = malloc(WIDE_N * sizeof *y);
	if (!X || !y) {
		CHECK(0, "out of memory");
		free(X);
		free(y);
		return;
	}
	stacked_modes(X, y, WIDE_N, WIDE_MODES, 0, 5);
	pmm_regress_input in = input(WIDE_N, WIDE_P, X, y, 1);
	pmm_regress_csc *A = NULL;
	pmm_regress_result *d = NULL, *sp = NULL;
	both_engines(&in, X, &A, &d, &sp, ", 141 columns");
	if (d && sp) {
		double hd = 0, hs = 0;
		for (size_t i = 0; i < WIDE_N; i++) {
			hd += d->leverage[i];
			hs += sp->leverage[i];
		}
		CHECK_REL(hd, (double)WIDE_P, 1e-9); /* trace of the hat matrix = rank */
		CHECK_REL(hs, (double)WIDE_P, 1e-9);
		compare_engines(d, sp, "141 columns (SuiteSparseQR blocks)");
		CHECK(sp->refined && !d->refined,
		      "SuiteSparseQR's blocks give no residual norm: refined (%d), dense by the rule (%d)",
		      sp->refined, d->refined);
	}
	pmm_regress_result_free(d);
	pmm_regress_result_free(sp);
	pmm_regress_csc_free(A);
	free(X);
	free(y);
}

static void compare_engines(const pmm_regress_result *d,
			    const pmm_regress_result *sp, const char *what)
{
	CHECK(d->rank == sp->rank && d->n_aliased == sp->n_aliased,
	      "%s: rank %zu vs %zu", what, d->rank, sp->rank);
	for (size_t j = 0; j < d->ncol; j++) {
		CHECK(d->coef[j].aliased == sp->coef[j].aliased, "%s: aliased %zu", what, j);
		if (d->coef[j].aliased || sp->coef[j].aliased)
			continue;
		CHECK_REL(sp->coef[j].value, d->coef[j].value, 1e-11);
		CHECK_REL(sp->coef[j].se, d->coef[j].se, 1e-11);
		if (j > 0)
			CHECK_REL(sp->coef[j].vif, d->coef[j].vif, 1e-11);
	}
	CHECK_REL(sp->rss, d->rss, 1e-12);
	CHECK_REL(sp->r2, d->r2, 1e-13);
	CHECK_REL(sp->f, d->f, 1e-11);
	CHECK_REL(sp->aic, d->aic, 1e-12);
	if (d->press == d->press) /* not NaN: rows kept */
		CHECK_REL(sp->press, d->press, 1e-11);
	if (d->rank == d->ncol)
		CHECK_REL(sp->cond, d->cond, 1e-8);
	if (d->leverage && sp->leverage) {
		double worst = 0, resid = 0;
		for (size_t i = 0; i < d->n; i++) {
			worst = fmax(worst, fabs(sp->leverage[i] - d->leverage[i]));
			resid = fmax(resid, fabs(sp->resid[i] - d->resid[i]));
		}
		CHECK(worst < 1e-14, "%s: leverage difference %g", what, worst);
		CHECK(resid < 1e-12, "%s: residual difference %g", what, resid);
	}
}

static void test_multiblock(void)
{
	double *X = malloc((size_t)MB_N * MB_P * sizeof *X);
	double *y = malloc(MB_N * sizeof *y);
	if (!X || !y) {
		CHECK(0, "out of memory");
		free(X);
		free(y);
		return;
	}
	for (int deficient = 0; deficient < 2; deficient++) {
		multiblock_design(X, y, deficient);
		pmm_regress_input in = input(MB_N, MB_P, X, y, 1);
		pmm_regress_csc *A = NULL;
		CHECK(pmm_regress_csc_from_dense(X, MB_N, MB_P, &A) == PMM_OK, "csc");
		in.A = A;
		const unsigned flags[2] = {0, PMM_REGRESS_NO_REFINE | PMM_REGRESS_NO_ROW_VECTORS};
		for (int f = 0; f < 2; f++) {
			in.flags = flags[f];
			pmm_regress_result *d = NULL, *sp = NULL;
			int want = deficient ? PMM_ESINGULAR : PMM_OK;
			CHECK(pmm_regress_dense(&in, &d, NULL) == want, "dense");
			CHECK(pmm_regress_sparse(&in, &sp, NULL) == want, "sparse");
			if (d && sp)
				compare_engines(d, sp, deficient ? "multiblock, aliased"
								 : "multiblock");
			if (sp && deficient && sp->n_aliased == 1) {
				/* one of the dependent trio, reproduced by its combination */
				size_t j = sp->aliased[0], first = 1 + (MB_MODES - 1) * 10;
				CHECK(j == first || j == first + 3 || j == first + 9,
				      "aliased column %zu", j);
				double worst = 0;
				for (size_t i = MB_N - 1000; i < MB_N; i++) {
					double v = 0;
					for (size_t k = 0; k < MB_P; k++)
						v += sp->alias_comb[k] * X[i * MB_P + k];
					worst = fmax(worst, fabs(v - X[i * MB_P + j]));
				}
				CHECK(worst < 1e-12, "combination error %g", worst);
				CHECK(isinf(sp->cond), "cond %g", sp->cond);
			}
			pmm_regress_result_free(d);
			pmm_regress_result_free(sp);
		}
		pmm_regress_csc_free(A);
	}
	free(X);
	free(y);
}

/* The sparse engine's zero column and all-zero design: aliased, named, no
 * crash; the zero design has rank 0 and fits nothing. */
static void test_sparse_zero_column(void)
{
	enum { N = 8 };
	double X[N * 3], y[N];
	pmm_regress_input in = zero_column_design(N, X, y);
	pmm_regress_csc *A = NULL;
	pmm_regress_csc_from_dense(X, N, 3, &A);
	in.A = A;
	pmm_regress_result *r = NULL, *d = NULL;
	CHECK(pmm_regress_sparse(&in, &r, NULL) == PMM_ESINGULAR, "zero column");
	CHECK(pmm_regress_dense(&in, &d, NULL) == PMM_ESINGULAR, "zero column, dense");
	if (r && d) {
		CHECK(r->n_aliased == 1 && r->aliased[0] == 1, "x2 aliased");
		char buf[128];
		pmm_regress_aliased_text(r, buf, sizeof buf);
		CHECK(strstr(buf, "zero column") != NULL, "%s", buf);
		CHECK_REL(r->coef[2].value, d->coef[2].value, 1e-13);
		CHECK_REL(r->coef[2].se, d->coef[2].se, 1e-12);
		CHECK_REL(r->press, d->press, 1e-12);
	}
	pmm_regress_result_free(r);
	pmm_regress_result_free(d);
	pmm_regress_csc_free(A);

	double Z[N] = {0};
	long cp[2] = {0, 0}, ri[1] = {0};
	double v[1] = {0};
	pmm_regress_csc Az = {N, 1, cp, ri, v};
	in = input(N, 1, Z, y, 0);
	in.A = &Az;
	CHECK(pmm_regress_sparse(&in, &r, NULL) == PMM_ESINGULAR, "zero design");
	if (r) {
		CHECK(r->rank == 0 && r->coef[0].aliased && r->coef[0].value == 0,
		      "rank %zu", r->rank);
		CHECK_REL(r->rss, r->tss, 1e-15);
	}
	pmm_regress_result_free(r);
}

/* The RSS workspace: every subset of a 6-column design against a full
 * dense fit of that subset, by both methods. */
static void test_workspace(void)
{
	enum { N = 60, P = 6 };
	double X[N * P], y[N], Xs[N * P];
	uint64_t s = 13;
	for (size_t i = 0; i < N; i++) {
		double a = noise(&s), b = noise(&s);
		double *row = X + i * P;
		row[0] = 1; row[1] = a; row[2] = b; row[3] = a * a * a;
		row[4] = a * b * b; row[5] = 100 * (b + 0.1 * noise(&s));
		y[i] = 1 + a - b + 0.3 * row[3] + 0.01 * row[5] + 0.05 * noise(&s);
	}
	pmm_regress_ws *ws = NULL;
	CHECK(pmm_regress_ws_new(X, y, N, P, &ws) == PMM_OK, "ws");
	if (!ws)
		return;
	CHECK(pmm_regress_ws_n(ws) == N && pmm_regress_ws_p(ws) == P, "dims");
	double worst_fast = 0, worst_acc = 0;
	for (unsigned mask = 1; mask < (1u << P); mask++) {
		size_t cols[P], k = 0;
		for (size_t j = 0; j < P; j++)
			if (mask & (1u << j))
				cols[k++] = j;
		for (size_t i = 0; i < N; i++)
			for (size_t c = 0; c < k; c++)
				Xs[i * k + c] = X[i * P + cols[c]];
		pmm_regress_input in = input(N, k, Xs, y, 0);
		pmm_regress_result *r = NULL;
		pmm_regress_dense(&in, &r, NULL);
		double fast = -1, acc = -1;
		CHECK(pmm_regress_ws_rss(ws, cols, k, PMM_RSS_FAST, &fast) == PMM_OK, "fast %u", mask);
		CHECK(pmm_regress_ws_rss(ws, cols, k, PMM_RSS_ACCURATE, &acc) == PMM_OK, "acc %u", mask);
		if (r) {
			worst_fast = fmax(worst_fast, fabs(fast - r->rss) / r->rss);
			worst_acc = fmax(worst_acc, fabs(acc - r->rss) / r->rss);
		}
		pmm_regress_result_free(r);
	}
	CHECK(worst_fast < 1e-9, "fast RSS rel error %g", worst_fast);
	CHECK(worst_acc < 1e-12, "accurate RSS rel error %g", worst_acc);
	double rss;
	CHECK(pmm_regress_ws_rss(ws, NULL, 0, PMM_RSS_FAST, &rss) == PMM_OK &&
	      rss == pmm_regress_ws_tss(ws, PMM_REGRESS_UNCENTRED), "empty model");
	size_t one[1] = {0};
	CHECK(pmm_regress_ws_rss(ws, one, 1, PMM_RSS_ACCURATE, &rss) == PMM_OK, "mean");
	CHECK_REL(rss, pmm_regress_ws_tss(ws, PMM_REGRESS_CENTRED), 1e-12);
	size_t rep[2] = {1, 1}, bad[1] = {P};
	CHECK(pmm_regress_ws_rss(ws, rep, 2, PMM_RSS_FAST, &rss) == PMM_EINVAL, "repeated");
	CHECK(pmm_regress_ws_rss(ws, bad, 1, PMM_RSS_FAST, &rss) == PMM_EINVAL, "range");
	CHECK(pmm_regress_ws_rss(ws, one, 1, PMM_RSS_FAST, &rss) == PMM_OK, "flags reset");
	pmm_regress_ws_free(ws);

	/* a collinear pair is refused by both methods */
	for (size_t i = 0; i < N; i++)
		X[i * P + 4] = 2 * X[i * P + 1] - X[i * P + 2];
	CHECK(pmm_regress_ws_new(X, y, N, P, &ws) == PMM_OK, "ws2");
	size_t col3[3] = {1, 2, 4};
	CHECK(pmm_regress_ws_rss(ws, col3, 3, PMM_RSS_FAST, &rss) == PMM_ESINGULAR, "fast collinear");
	CHECK(pmm_regress_ws_rss(ws, col3, 3, PMM_RSS_ACCURATE, &rss) == PMM_ESINGULAR, "acc collinear");
	pmm_regress_ws_free(ws);
	CHECK(pmm_regress_ws_new(NULL, y, N, P, &ws) == PMM_EINVAL && ws == NULL, "NULL X");
}

int main(void)
{
	test_straight_line();
	test_conventions();
	test_press();
	test_vif(1);
	test_vif(0);
	test_collinear(0);
	test_collinear(1);
	test_zero_column();
	test_refusals();
	test_warnings();
	test_dense_vs_sparse();
	test_multiblock();
	test_wide_sparse();
	test_sparse_zero_column();
	test_workspace();
	return CHECK_DONE();
}
