/* Tests of ridge regression and truncated SVD (pmm/shrink.h):
 * - the OLS identities: ridge with a zero penalty and TSVD with full rank
 *   give the least-squares coefficients and standard errors of the QR
 *   engine (pmm_regress_dense) and NIST's certified Longley values;
 * - ridge with a penalty against the normal equations (X'X + lambda D^2) b
 *   = X'y solved here by Cholesky, and its df = tr(H) against the trace of
 *   the hat matrix formed explicitly;
 * - the GCV choice: no grid penalty has a smaller GCV; TSVD's k likewise;
 * - the Table-2 situation of the paper (mode A, six collinear candidates):
 *   ridge keeps every t ratio finite and its df below 6; refusals;
 * - on the shipped Esso Osaka campaign: every stage refitted, the models
 *   built, the report written. */
#include "check.h"

#include <gsl/gsl_linalg.h>
#include <pmm/campaign.h>
#include <pmm/regress.h>
#include <pmm/shrink.h>
#include <stdlib.h>
#include <string.h>

#ifndef PMM_SOURCE_DIR
#define PMM_SOURCE_DIR "."
#endif

static int read_longley(double *X, double *y, double *cert, double *cert_se)
{
	FILE *f = fopen(PMM_SOURCE_DIR "/testdata/nist/Longley.dat", "r");
	if (!f)
		return -1;
	char line[512];
	int in = 0, n = 0;
	while (fgets(line, sizeof line, f)) {
		int j;
		double v, s;
		if (sscanf(line, "coef %d %lf %lf", &j, &v, &s) == 3) {
			cert[j] = v;
			cert_se[j] = s;
		} else if (!strncmp(line, "data", 4)) {
			in = 1;
		} else if (in && n < 16) {
			double r[7];
			if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", r, r + 1, r + 2, r + 3, r + 4, r + 5, r + 6) == 7) {
				X[n * 7] = 1.0;
				for (int k = 0; k < 6; k++)
					X[n * 7 + 1 + k] = r[k];
				y[n++] = r[6];
			}
		}
	}
	fclose(f);
	return n == 16 ? 0 : -1;
}

static void test_ols_identity(void)
{
	double X[16 * 7], y[16], cert[7], cse[7];
	CHECK(read_longley(X, y, cert, cse) == 0, "Longley data");
	pmm_regress_input in = {.n = 16, .p = 7, .X = X, .y = y, .has_intercept = 1};
	pmm_regress_result *ols = NULL;
	pmm_error err = {0};
	CHECK(pmm_regress_dense(&in, &ols, &err) == PMM_OK, "QR fit");
	pmm_shrink_fit *r = NULL, *t = NULL;
	CHECK(pmm_shrink_ridge(X, y, 16, 7, 0.0, &r) == PMM_OK, "ridge 0");
	CHECK(pmm_shrink_tsvd(X, y, 16, 7, 7, &t) == PMM_OK, "tsvd 7");
	if (!r || !t || !ols)
		return;
	double worst_r = 0, worst_t = 0, worst_c = 0, worst_se = 0;
	for (int j = 0; j < 7; j++) {
		worst_r = fmax(worst_r, fabs(r->coef[j] - ols->coef[j].value) / fabs(ols->coef[j].value));
		worst_t = fmax(worst_t, fabs(t->coef[j] - ols->coef[j].value) / fabs(ols->coef[j].value));
		worst_c = fmax(worst_c, fabs(r->coef[j] - cert[j]) / fabs(cert[j]));
		worst_se = fmax(worst_se, fabs(r->se[j] - cse[j]) / cse[j]);
		worst_se = fmax(worst_se, fabs(t->se[j] - ols->coef[j].se) / ols->coef[j].se);
	}
	printf("Longley: ridge(0) vs QR %.2g, TSVD(7) vs QR %.2g, vs certified %.2g, SEs %.2g (relative); "
	       "df %g %g, cond %.3g\n", worst_r, worst_t, worst_c, worst_se, r->df, t->df, r->cond);
	CHECK(worst_r < 1e-8 && worst_t < 1e-8, "zero-penalty ridge and full TSVD equal OLS");
	CHECK(worst_c < 1e-7, "certified coefficients (LRE > 7)");
	CHECK(worst_se < 1e-7, "standard errors equal OLS");
	CHECK_NEAR(r->df, 7.0, 1e-12);
	CHECK_REL(r->rss, 836424.055505915, 1e-8);
	CHECK_REL(r->s, 304.854073561965, 1e-8);
	for (int i = 1; i < 7; i++)
		CHECK(r->sv[i] <= r->sv[i - 1], "singular values descending");
	pmm_shrink_fit_free(r);
	pmm_shrink_fit_free(t);
	pmm_regress_result_free(ols);
}

/* (X'X + lambda D^2) b = X'y by Cholesky, and tr(X (X'X + lambda D^2)^-1 X'). */
static void normal_equations(const double *X, const double *y, size_t n, size_t p, double lambda,
			     double *b, double *df)
{
	gsl_matrix *A = gsl_matrix_calloc(p, p);
	gsl_vector *c = gsl_vector_calloc(p), *x = gsl_vector_alloc(p);
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < p; j++) {
			gsl_vector_set(c, j, gsl_vector_get(c, j) + X[i * p + j] * y[i]);
			for (size_t k = 0; k < p; k++)
				gsl_matrix_set(A, j, k, gsl_matrix_get(A, j, k) + X[i * p + j] * X[i * p + k]);
		}
	for (size_t j = 0; j < p; j++)
		gsl_matrix_set(A, j, j, gsl_matrix_get(A, j, j) * (1.0 + lambda));
	gsl_linalg_cholesky_decomp1(A);
	gsl_linalg_cholesky_solve(A, c, x);
	for (size_t j = 0; j < p; j++)
		b[j] = gsl_vector_get(x, j);
	*df = 0;
	for (size_t i = 0; i < n; i++) {
		gsl_vector_const_view row = gsl_vector_const_view_array(X + i * p, p);
		gsl_linalg_cholesky_solve(A, &row.vector, x);
		double h = 0;
		for (size_t j = 0; j < p; j++)
			h += X[i * p + j] * gsl_vector_get(x, j);
		*df += h;
	}
	gsl_matrix_free(A);
	gsl_vector_free(c);
	gsl_vector_free(x);
}

/* The paper's Table-2 situation: mode A at h/T 1.5, N' = -1680 v + 435 vn
 * + 364 v|v| (x 1e-5) plus noise of SD 0.5e-4, six candidates. */
static size_t table2_design(double *X, double *y)
{
	size_t n = 0;
	unsigned long long s = 12345;
	for (int e = 0; e < 3; e++)
		for (int b = -20; b <= 20; b += 2) {
			double eta = 0.5 + 0.5 * e, v = -sin(b * M_PI / 180);
			double x[6] = {v, v * eta, v * fabs(v), v * fabs(v) * eta, v * eta * eta, v * v * v};
			memcpy(X + n * 6, x, sizeof x);
			/* a fixed noise sequence: sum of uniforms, SD 0.5e-4 */
			double u = 0;
			for (int k = 0; k < 12; k++) {
				s = s * 6364136223846793005ULL + 1442695040888963407ULL;
				u += (double)(s >> 11) / 9007199254740992.0;
			}
			y[n++] = -1680e-5 * v + 435e-5 * v * eta + 364e-5 * v * fabs(v) + 0.5e-4 * (u - 6);
		}
	return n;
}

static void test_ridge_and_gcv(void)
{
	double X[63 * 6], y[63], b[6], df;
	size_t n = table2_design(X, y);
	pmm_shrink_fit *r = NULL, *g = NULL, *t = NULL;
	CHECK(pmm_shrink_ridge(X, y, n, 6, 1e-3, &r) == PMM_OK, "ridge 1e-3");
	normal_equations(X, y, n, 6, 1e-3, b, &df);
	double worst = 0;
	for (int j = 0; j < 6; j++)
		worst = fmax(worst, fabs(r->coef[j] - b[j]) / fabs(b[j]));
	printf("ridge lambda 1e-3: vs normal equations %.2g relative; df %.6f vs trace %.6f\n", worst, r->df, df);
	CHECK(worst < 1e-8, "ridge coefficients");
	CHECK_NEAR(r->df, df, 1e-9);
	CHECK(pmm_shrink_ridge(X, y, n, 6, -1, &g) == PMM_OK, "ridge GCV");
	CHECK(pmm_shrink_tsvd(X, y, n, 6, 0, &t) == PMM_OK, "tsvd GCV");
	if (!g || !t)
		return;
	for (int i = -12; i <= 1; i++) {
		pmm_shrink_fit *q;
		pmm_shrink_ridge(X, y, n, 6, pow(10, i) * g->sv[0] * g->sv[0], &q);
		CHECK(q->gcv >= g->gcv * (1 - 1e-9), "GCV at lambda 1e%d x s0^2: %.6g < chosen %.6g", i, q->gcv, g->gcv);
		pmm_shrink_fit_free(q);
	}
	for (size_t k = 1; k <= 6; k++) {
		pmm_shrink_fit *q;
		pmm_shrink_tsvd(X, y, n, 6, k, &q);
		CHECK(q->gcv >= t->gcv * (1 - 1e-12), "TSVD GCV at k = %zu below the chosen", k);
		pmm_shrink_fit_free(q);
	}
	printf("Table-2 situation: ridge lambda %.3g df %.2f, coefficients x1e5:", g->lambda, g->df);
	for (int j = 0; j < 6; j++)
		printf(" %.1f (t %.1f)", 1e5 * g->coef[j], g->t[j]);
	printf("\n  TSVD k = %zu:", t->k);
	for (int j = 0; j < 6; j++)
		printf(" %.1f (t %.1f)", 1e5 * t->coef[j], t->t[j]);
	printf("\n");
	CHECK(g->df < 6 && g->df > 2, "ridge df between the true 3 and the 6 candidates: %g", g->df);
	for (int j = 0; j < 6; j++)
		CHECK(isfinite(g->t[j]) && isfinite(t->t[j]), "finite t");
	pmm_shrink_fit_free(r);
	pmm_shrink_fit_free(g);
	pmm_shrink_fit_free(t);
	/* refusals */
	pmm_shrink_fit *q = NULL;
	CHECK(pmm_shrink_ridge(X, y, 6, 6, -1, &q) == PMM_EDATA && !q, "n <= p");
	CHECK(pmm_shrink_tsvd(X, y, n, 6, 7, &q) == PMM_ERANGE, "k > p");
	double Z[63 * 2];
	for (size_t i = 0; i < n; i++)
		Z[2 * i] = Z[2 * i + 1] = X[6 * i];
	CHECK(pmm_shrink_ridge(Z, y, n, 2, 0.0, &q) == PMM_ESINGULAR, "aliased columns, no penalty");
	CHECK(pmm_shrink_ridge(Z, y, n, 2, -1, &q) == PMM_OK, "aliased columns, GCV penalty");
	if (q)
		CHECK_REL(q->coef[0], q->coef[1], 1e-10);
	pmm_shrink_fit_free(q);
}

static void test_campaign(void)
{
	pmm_campaign *c;
	pmm_error err = {0};
	if (pmm_campaign_read(PMM_SOURCE_DIR "/testdata/esso-osaka/campaign/campaign.ini", &c, &err)) {
		CHECK(0, "campaign: %s", err.text);
		return;
	}
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	pmm_campaign_fit *f;
	CHECK(pmm_campaign_fit_run(c, &fo, &f, &err) == PMM_OK, "%s", err.text);
	pmm_shrink_condition *s = NULL;
	size_t k = 0; /* h/T 1.5, ahead */
	while (k + 1 < f->ncond && (fabs(f->cond[k].h_T - 1.5) > 1e-6 || f->cond[k].regime != PMM_REGIME_AHEAD))
		k++;
	CHECK(pmm_shrink_condition_run(c, f, k, &s, &err) == PMM_OK, "%s", err.text);
	if (s) {
		CHECK(s->nstage == 6, "six stages: %zu", s->nstage);
		for (size_t i = 0; i < s->nstage; i++)
			for (int m = 0; m < PMM_SHRINK_METHODS; m++)
				CHECK(s->stage[i].fit[m] != NULL, "stage %zu method %d", i, m);
		/* the static stages see the design's own responses: OLS on all
		 * candidates there is the QR fit of all candidates */
		const pmm_shrink_stage *st = &s->stage[0];
		pmm_regress_input in = {.n = st->design->n, .p = st->design->p, .X = st->design->X,
					.y = st->design->y};
		pmm_regress_result *q = NULL;
		pmm_regress_dense(&in, &q, &err);
		double worst = 0;
		for (size_t j = 0; q && j < st->design->p; j++)
			worst = fmax(worst, fabs(st->fit[PMM_SHRINK_OLS]->coef[j] - q->coef[j].value) / q->coef[j].se);
		CHECK(worst < 1e-6, "stage 0 OLS of all candidates = QR (%.3g SE)", worst);
		pmm_regress_result_free(q);
		pmm_report_opts ro;
		pmm_report_default(&ro);
		FILE *devnull = fopen("/dev/null", "w");
		for (size_t i = 0; i < s->nstage; i++)
			CHECK(pmm_shrink_report(devnull, &s->stage[i], &ro) == PMM_OK, "report");
		fclose(devnull);
		ro.format = PMM_REPORT_TEXT;
		pmm_shrink_report(stdout, &s->stage[3], &ro);
		for (int m = 0; m < PMM_SHRINK_METHODS; m++)
			CHECK(s->model[m] != NULL, "model %d", m);
	}
	pmm_shrink_condition_free(s);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
}

int main(void)
{
	static check_step *const steps[] = {test_ols_identity, test_ridge_and_gcv, test_campaign};
	return check_run(CHECK_STEPS(steps));
}
