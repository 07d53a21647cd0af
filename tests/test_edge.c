/* Numeric edge cases through the library (issue 9; the behaviours are listed
 * in docs/robustness.md, "Numeric edge cases"): zero speed, zero amplitude,
 * a single run per mode, constant columns, exactly collinear terms, huge and
 * tiny magnitudes. Each case states the behaviour it pins down: an error
 * with its code and text, or a result with its defined values (NaN where a
 * statistic is 0/0, by definition, never an infinity passed off as a
 * number).
 *
 * Runs are written as small campaigns in a temporary folder: a static drift
 * run (mode A) and a pure sway run (mode C, Esso Osaka's 0.3768 rad/s at
 * 0.5848 m/s) whose logs are made here, so that each case changes one thing. */
#include "check.h"
#include "tmpdir.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/regress.h>
#include <pmm/series.h>

#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[64];

/* ---- campaigns and logs ---- */

static void path_of(char *buf, size_t size, const char *name)
{
	snprintf(buf, size, "%s/%s", dir, name);
}

/* A campaign of one run: mode, nominal speed and the log's file name. */
static void write_campaign(const char *name, char mode, const char *speed, const char *log)
{
	char p[128];
	path_of(p, sizeof p, name);
	FILE *f = fopen(p, "w");
	if (!f)
		return;
	fprintf(f, "[campaign]\nname = edge\n\n[ship]\nlpp = 8.125\nbeam = 1.325\ndraught = 0.545\n"
		   "mass = 4875.7\nradius_of_gyration = 2.03\n\n[channels]\nsway = y m\nyaw = psi rad\n\n"
		   "[run R1]\nfile = %s\nmode = %c\nh_T = 11.9\nspeed = %s\n", log, mode, speed);
	if (mode == 'C')
		fprintf(f, "frequency = 0.3768\nsway_amplitude = 0.2\n");
	else
		fprintf(f, "drift = 4\n");
	fclose(f);
}

/* A log of 80 s at 4 Hz: carriage speed U, sway y = ya sin(w t), forces
 * Y = Y0 + Ya cos(w t) + Yb sin(w t) (N likewise, X constant), plus a small
 * deterministic ripple at 7 w so that residuals are not exactly zero. */
static void write_log(const char *name, double U, double ya, double Ya, double Yb)
{
	char p[128];
	path_of(p, sizeof p, name);
	FILE *f = fopen(p, "w");
	if (!f)
		return;
	const double w = 0.3768;
	fprintf(f, "time,U,y,psi,X,Y,N\n");
	for (int i = 0; i <= 320; i++) {
		double t = 0.25 * i, ripple = 1e-3 * sin(7 * w * t + 0.3);
		fprintf(f, "%.17g,%.17g,%.17g,0,%.17g,%.17g,%.17g\n", t, U, ya * sin(w * t),
			-1.5 + ripple, -3 + Ya * cos(w * t) + Yb * sin(w * t) + ripple,
			-1 + 0.3 * Ya * cos(w * t) + 0.3 * Yb * sin(w * t) + ripple);
	}
	fclose(f);
}

/* Reads the campaign and analyses its only run. */
static int analyse(const char *campaign, pmm_run_result *res, pmm_error *err)
{
	char p[128];
	path_of(p, sizeof p, campaign);
	pmm_campaign *c = NULL;
	int st = pmm_campaign_read(p, &c, err);
	if (st == PMM_OK)
		st = pmm_analysis_run(c, &c->run[0], res, err);
	pmm_campaign_free(c);
	return st;
}

/* One run of mode at nominal speed (as the campaign file says it) on the
 * log name.csv (write_log's U, ya, Ya, Yb) in the campaign name.ini: both
 * written, then analysed. Returns the status, err set. */
static int run_case(const char *name, char mode, const char *nominal, double U, double ya, double Ya, double Yb,
		    pmm_run_result *res, pmm_error *err)
{
	char log[64], ini[64];
	snprintf(log, sizeof log, "%s.csv", name);
	snprintf(ini, sizeof ini, "%s.ini", name);
	write_log(log, U, ya, Ya, Yb);
	write_campaign(ini, mode, nominal, log);
	return analyse(ini, res, err);
}

static int says(const pmm_error *e, const char *want)
{
	return strstr(e->text, want) != NULL;
}

/* ---- zero speed ---- */

/* A nominal speed of 0 is refused when the campaign is read; a measured
 * carriage speed of 0 when the run is analysed; and a positive speed so
 * small that 1/2 rho U^2 underflows is refused too, instead of giving
 * infinite prime forces flagged `ok`. */
static void test_zero_speed(void)
{
	pmm_run_result res;
	pmm_error err = {0};
	int st = run_case("zero-nominal", 'A', "0", 0.5848, 0, 0, 0, &res, &err);
	CHECK(st == PMM_EDATA && says(&err, "run 'R1' needs a positive nominal speed"),
	      "nominal 0: %d %s", st, err.text);

	st = run_case("zero-measured", 'A', "0.5848", 0, 0, 0, 0, &res, &err);
	CHECK(st == PMM_EDATA && says(&err, "the mean carriage speed is 0 m/s; the prime system needs U > 0"),
	      "measured 0: %d %s", st, err.text);

	st = run_case("tiny-measured", 'A', "0.5848", 1e-200, 0, 0, 0, &res, &err);
	CHECK(st == PMM_EDATA && says(&err, "is not finite in the prime system"),
	      "measured 1e-200: %d %s", st, err.text);

	st = run_case("astern", 'A', "0.5848", -0.5848, 0, 0, 0, &res, &err);
	CHECK(st == PMM_EDATA && says(&err, "needs U > 0"), "measured < 0: %d %s", st, err.text);

	/* the control: the same run at speed is analysed */
	st = run_case("a", 'A', "0.5848", 0.5848, 0, 0, 0, &res, &err);
	CHECK(st == PMM_OK, "the control run: %s", err.text);
	CHECK_REL(res.U, 0.5848, 1e-12);
}

/* ---- zero amplitude ---- */

/* A pure sway run whose sway motion is absent is refused (the motion does
 * not match the declared mode); one whose forces do not oscillate is
 * analysed, with zero first harmonics and the `snr` flag (no signal). */
static void test_zero_amplitude(void)
{
	pmm_run_result res;
	pmm_error err = {0};
	int st = run_case("c-still", 'C', "0.5848", 0.5848, 0, 2, 1, &res, &err);
	CHECK(st == PMM_EDATA && says(&err, "its sway amplitude is 0 m") &&
		      says(&err, "the motion does not match the mode"),
	      "no sway: %d %s", st, err.text);

	st = run_case("c-flat", 'C', "0.5848", 0.5848, 0.2, 0, 0, &res, &err);
	CHECK(st == PMM_OK, "flat forces: %s", err.text);
	if (st == PMM_OK) {
		CHECK(fabs(res.Y.in) < 1e-9 && fabs(res.Y.out) < 1e-9, "Y' in %g out %g", res.Y.in,
		      res.Y.out);
		CHECK(res.flags & PMM_FLAG_SNR, "flags %#x: no snr flag on forces without a signal",
		      res.flags);
		CHECK(isfinite(res.Y.mean) && isfinite(res.N.mean), "means not finite");
	}

	/* the control: forces that oscillate give their harmonics, unflagged */
	st = run_case("c", 'C', "0.5848", 0.5848, 0.2, 2, 1, &res, &err);
	CHECK(st == PMM_OK && !(res.flags & PMM_FLAG_SNR), "the control run: %d flags %#x %s", st,
	      res.flags, err.text);
}

/* ---- regression helpers ---- */

static pmm_regress_result *fit(size_t n, size_t p, const double *X, const double *y, int icpt,
			       unsigned flags, int *status, pmm_error *err)
{
	pmm_regress_input in = {.n = n, .p = p, .X = X, .y = y, .has_intercept = icpt, .intercept_col = 0,
				.flags = flags};
	pmm_regress_result *r = NULL;
	pmm_error_clear(err);
	*status = pmm_regress_dense(&in, &r, err);
	return r;
}

#define NR 40

/* Rows x = -2 .. 1.9: columns 1, x, x^3; y = 0.5 + 2 x - 0.25 x^3 + noise. */
static void cubic(double *X, double *y, double noise)
{
	for (int i = 0; i < NR; i++) {
		double x = 0.1 * i - 2;
		X[3 * i] = 1;
		X[3 * i + 1] = x;
		X[3 * i + 2] = x * x * x;
		y[i] = 0.5 + 2 * x - 0.25 * x * x * x + noise * sin(3.7 * i);
	}
}

/* ---- a single run per mode ---- */

/* One run per mode gives as many observations as coefficients. Least
 * squares refuses that by default (no residual degrees of freedom); asked
 * to, it interpolates, with every statistic that needs a residual variance
 * NaN by definition. The quick look takes its slope from the one run. */
static void test_single_run(void)
{
	double X[9] = {1, 1, 1, 1, 2, 8, 1, 3, 27}, y[3] = {2, 3, 4};
	pmm_error err = {0};
	int st;
	pmm_regress_result *r = fit(3, 3, X, y, 1, 0, &st, &err);
	CHECK(st == PMM_EDATA && r == NULL && says(&err, "least squares needs n > p"),
	      "n == p: %d %s", st, err.text);
	r = fit(3, 3, X, y, 1, PMM_REGRESS_ALLOW_SATURATED, &st, &err);
	CHECK(st == PMM_OK && r, "saturated: %d %s", st, err.text);
	if (r) {
		CHECK(r->saturated && r->df_resid == 0, "saturated %d df %zu", r->saturated, r->df_resid);
		CHECK(r->warnings & PMM_REGRESS_WARN_SATURATED, "no saturation warning");
		CHECK_NEAR(r->coef[0].value, 1, 1e-12);
		CHECK_NEAR(r->coef[1].value, 1, 1e-12);
		CHECK_NEAR(r->coef[2].value, 0, 1e-12);
		CHECK(isnan(r->s) && isnan(r->coef[1].se) && isnan(r->coef[1].t) && isnan(r->f),
		      "s %g se %g t %g F %g: expected NaN", r->s, r->coef[1].se, r->coef[1].t, r->f);
	}
	pmm_regress_result_free(r);

	/* the quick look from one pure sway run: Y'v = out / v'a, Y'v. = -in / v.'a */
	pmm_run_result one;
	memset(&one, 0, sizeof one);
	one.mode = 'C';
	one.h_T = 11.9;
	one.Fn = 0.0655;
	one.v_amp = 0.05;
	one.vdot_amp = 0.0232;
	one.Y.out = -1.2e-3;
	one.Y.in = 4.0e-5;
	one.N.out = -3.1e-4;
	one.N.in = 1.0e-6;
	pmm_linear lin;
	size_t nlin = 0;
	st = pmm_analysis_quicklook(&one, 1, &lin, 1, &nlin);
	CHECK(st == PMM_OK && nlin == 1, "quick look: %d, %zu conditions", st, nlin);
	if (st == PMM_OK && nlin == 1) {
		CHECK(lin.nsway == 1 && lin.nyaw == 0, "nsway %d nyaw %d", lin.nsway, lin.nyaw);
		CHECK_REL(lin.yv, -1.2e-3 / 0.05, 1e-12);
		CHECK_REL(lin.yvd, -4.0e-5 / 0.0232, 1e-12);
		CHECK(isnan(lin.yr) && isnan(lin.nr), "no yaw run: Y'r %g N'r %g, expected NaN", lin.yr,
		      lin.nr);
	}
}

/* ---- constant columns ---- */

/* A constant column beside the intercept, and a column of zeros, are
 * aliased: PMM_ESINGULAR with the fit of the estimable columns and the
 * combination that makes the aliased one (7 times the intercept; nothing).
 * An intercept column that is not constant is refused. A constant
 * response fits exactly: rss = s = 0, the SEs 0, and R^2 and F, which
 * divide by the zero total sum of squares, NaN. */
static void test_constant_columns(void)
{
	double X[3 * NR], y[NR];
	pmm_error err = {0};
	int st;
	cubic(X, y, 0.01);
	for (int i = 0; i < NR; i++)
		X[3 * i + 2] = 7;
	pmm_regress_result *r = fit(NR, 3, X, y, 1, 0, &st, &err);
	CHECK(st == PMM_ESINGULAR && r, "constant column: %d %s", st, err.text);
	if (r) {
		CHECK(r->rank == 2 && r->n_aliased == 1 && r->aliased[0] == 2, "rank %zu aliased %zu",
		      r->rank, r->n_aliased ? r->aliased[0] : 99);
		CHECK_NEAR(r->alias_comb[0], 7, 1e-12);
		CHECK_NEAR(r->alias_comb[1], 0, 1e-12);
		CHECK(r->coef[2].aliased && r->coef[2].value == 0 && isnan(r->coef[2].se),
		      "the aliased coefficient is not 0 with NaN se");
		CHECK(isfinite(r->coef[1].se) && r->coef[1].se > 0, "estimable se %g", r->coef[1].se);
	}
	pmm_regress_result_free(r);

	for (int i = 0; i < NR; i++)
		X[3 * i + 2] = 0;
	r = fit(NR, 3, X, y, 1, 0, &st, &err);
	CHECK(st == PMM_ESINGULAR && r && r->n_aliased == 1 && r->aliased[0] == 2,
	      "zero column: %d %s", st, err.text);
	if (r)
		CHECK(r->alias_comb[0] == 0 && r->alias_comb[1] == 0, "a zero column is a combination of nothing");
	pmm_regress_result_free(r);

	cubic(X, y, 0.01);
	X[0] = 1.5;
	r = fit(NR, 3, X, y, 1, 0, &st, &err);
	CHECK(st == PMM_EDATA && !r, "an intercept column that is not constant: %d %s", st, err.text);
	pmm_regress_result_free(r);

	cubic(X, y, 0);
	for (int i = 0; i < NR; i++)
		y[i] = 4;
	r = fit(NR, 3, X, y, 1, 0, &st, &err);
	CHECK(st == PMM_OK && r, "constant response: %d %s", st, err.text);
	if (r) {
		CHECK_NEAR(r->coef[0].value, 4, 1e-13);
		CHECK_NEAR(r->coef[1].value, 0, 1e-13);
		CHECK(r->rss == 0 && r->s == 0 && r->tss == 0, "rss %g s %g tss %g", r->rss, r->s, r->tss);
		CHECK(isnan(r->r2) && isnan(r->f), "R^2 %g F %g: expected NaN (0/0)", r->r2, r->f);
	}
	pmm_regress_result_free(r);
}

/* ---- exactly collinear terms ---- */

/* x3 = x1 - 2 x2 exactly: rank 2, the last column aliased with the
 * combination (1, -2), the estimable coefficients exact; the sparse engine
 * names the same column. */
static void test_collinear(void)
{
	double X[3 * NR], y[NR];
	for (int i = 0; i < NR; i++) {
		double x = 0.1 * i - 2;
		X[3 * i] = x;
		X[3 * i + 1] = x * x;
		X[3 * i + 2] = x - 2 * x * x;
		y[i] = 3 * x + 0.5 * x * x + 0.01 * sin(3.7 * i);
	}
	pmm_error err = {0};
	int st;
	pmm_regress_result *r = fit(NR, 3, X, y, 0, 0, &st, &err);
	CHECK(st == PMM_ESINGULAR && r, "collinear: %d %s", st, err.text);
	if (r) {
		CHECK(r->rank == 2 && r->n_aliased == 1 && r->aliased[0] == 2, "rank %zu", r->rank);
		CHECK(r->warnings & PMM_REGRESS_WARN_ALIASED, "no aliased warning");
		CHECK_NEAR(r->alias_comb[0], 1, 1e-12);
		CHECK_NEAR(r->alias_comb[1], -2, 1e-12);
		CHECK_NEAR(r->coef[0].value, 3, 1e-2);
		CHECK(isfinite(r->coef[0].se) && isfinite(r->coef[1].se), "estimable se not finite");
	}
	pmm_regress_csc *A = NULL;
	CHECK(pmm_regress_csc_from_dense(X, NR, 3, &A) == PMM_OK, "csc");
	pmm_regress_input in = {.n = NR, .p = 3, .A = A, .y = y};
	pmm_regress_result *rs = NULL;
	st = pmm_regress_sparse(&in, &rs, &err);
	CHECK(st == PMM_ESINGULAR && rs && rs->n_aliased == 1 && rs->aliased[0] == 2,
	      "sparse: %d %s", st, err.text);
	if (r && rs)
		CHECK_REL(rs->coef[0].value, r->coef[0].value, 1e-10);
	pmm_regress_result_free(rs);
	pmm_regress_csc_free(A);
	pmm_regress_result_free(r);
}

/* ---- huge and tiny magnitudes ---- */

/* Columns scaled by 1e150 and 1e-150: the engine scales columns to unit
 * length, so the coefficients scale back exactly and t, R^2 do not move.
 * The response scaled by 1e100 or 1e-100: every value scales with it, every
 * ratio stays. (Beyond about 1e150 the squared residuals leave the double
 * range: docs/robustness.md, open issues.) Number parsing: the largest
 * double is a number, 1e309 is not, values below the smallest subnormal
 * round to zero as IEEE rounding says, -0 keeps its sign. */
static void test_magnitudes(void)
{
	double X[3 * NR], y[NR], Xs[3 * NR], ys[NR];
	pmm_error err = {0};
	int st;
	cubic(X, y, 0.01);
	pmm_regress_result *ref = fit(NR, 3, X, y, 1, 0, &st, &err);
	CHECK(st == PMM_OK && ref, "reference: %s", err.text);
	if (!ref)
		return;
	memcpy(Xs, X, sizeof X);
	for (int i = 0; i < NR; i++) {
		Xs[3 * i + 1] *= 1e150;
		Xs[3 * i + 2] *= 1e-150;
	}
	pmm_regress_result *r = fit(NR, 3, Xs, y, 1, 0, &st, &err);
	CHECK(st == PMM_OK && r, "scaled columns: %d %s", st, err.text);
	if (r) {
		CHECK_REL(r->coef[1].value * 1e150, ref->coef[1].value, 1e-12);
		CHECK_REL(r->coef[2].value * 1e-150, ref->coef[2].value, 1e-12);
		CHECK_REL(r->coef[1].t, ref->coef[1].t, 1e-10);
		CHECK_REL(r->r2, ref->r2, 1e-12);
		CHECK(!(r->warnings & PMM_REGRESS_WARN_COND), "a scaling is not ill-conditioning");
	}
	pmm_regress_result_free(r);
	static const double scale[] = {1e100, 1e-100};
	for (int k = 0; k < 2; k++) {
		for (int i = 0; i < NR; i++)
			ys[i] = y[i] * scale[k];
		r = fit(NR, 3, X, ys, 1, 0, &st, &err);
		CHECK(st == PMM_OK && r, "y * %g: %d %s", scale[k], st, err.text);
		if (!r)
			continue;
		for (int j = 0; j < 3; j++) {
			CHECK_REL(r->coef[j].value / scale[k], ref->coef[j].value, 1e-12);
			CHECK_REL(r->coef[j].t, ref->coef[j].t, 1e-9);
		}
		CHECK_REL(r->s / scale[k], ref->s, 1e-10);
		CHECK_REL(r->r2, ref->r2, 1e-12);
		CHECK_REL(r->f, ref->f, 1e-9);
		pmm_regress_result_free(r);
	}
	pmm_regress_result_free(ref);

	static const struct {
		const char *text;
		int status;
		double value;
	} num[] = {
		{"1.7976931348623157e308", 0, DBL_MAX}, {"1e309", -1, 0},      {"-1e309", -1, 0},
		{"4.9406564584124654e-324", 0, 4.9406564584124654e-324},     {"2e-324", 0, 0},
		{"1e-400", 0, 0},                        {"2.2250738585072014e-308", 0, DBL_MIN},
	};
	for (size_t i = 0; i < sizeof num / sizeof num[0]; i++) {
		double v = -1;
		int rc = pmm_number_parse(num[i].text, strlen(num[i].text), &v);
		CHECK(rc == num[i].status, "'%s': %d", num[i].text, rc);
		if (rc == 0)
			CHECK(v == num[i].value, "'%s' read as %.17g", num[i].text, v);
	}
	double z = 1;
	CHECK(pmm_number_parse("-0", 2, &z) == 0 && z == 0 && signbit(z), "-0 lost its sign");
	CHECK(pmm_number_parse("-1e-400", 7, &z) == 0 && z == 0 && signbit(z), "-1e-400: %g", z);

	/* a run with values at the edges of a log's range: tiny forces are
	 * numbers, not errors; a force of 1e309 is an error naming the field */
	char p[128];
	path_of(p, sizeof p, "range.csv");
	FILE *f = fopen(p, "w");
	if (f) {
		fprintf(f, "time,X\n0,1e-320\n1,-4.9e-324\n2,1e308\n3,1e309\n");
		fclose(f);
	}
	const char *names[] = {"time", "X"};
	pmm_series *s = NULL;
	st = pmm_series_read(p, names, 2, &s, &err);
	CHECK(st == PMM_EPARSE && err.line == 5 && err.column == 2 && says(&err, "found '1e309'"),
	      "1e309 in a log: %d at %ld:%ld %s", st, err.line, err.column, err.text);
	pmm_series_free(s);
}

int main(void)
{
	static check_step *const steps[] = {test_zero_speed, test_zero_amplitude, test_single_run,
					    test_constant_columns, test_collinear, test_magnitudes};
	return test_tmpdir_main(dir, sizeof dir, "edge", CHECK_STEPS(steps));
}
