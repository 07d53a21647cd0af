/* The uncertainty of the derivatives (docs/uncertainty.md §4):
 * - the run log hook reproduces pmm_analysis_run bit for bit, and the refit
 *   on the fit's own results gives the fit's values;
 * - each input on its own moves the derivatives as a hand calculation says
 *   (on the deep-water conditions of the shipped campaign)
 *   (1 % speed: every static prime force and derivative by 2 %; Lpp: 2 % X
 *   and Y, 3 % N; a Y calibration: 1 % of Y only; 1 % of the mass: Y'v. by
 *   0.01 m'; a timing error: the harmonics rotated by w tau);
 * - with only the regression's scatter the precision is the fit's own
 *   standard errors (the static stage) and the covariance pmm mc draws from;
 * - the ITTC water table, the [uncertainty] reader and its errors;
 * - a simulated campaign whose stated inputs carry errors drawn from the
 *   stated distributions, repeated 200 times: the k = 2 intervals of the
 *   linear derivatives cover the truth in 92-98 % of the repeats; the Monte
 *   Carlo agrees with the linear method. */
#include <pmm/condition.h>
#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/mc.h>
#include <pmm/repeats.h>
#include <pmm/synth.h>
#include <pmm/uncertainty.h>

#include "check.h"
#include "tmpdir.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CAMPAIGN PMM_SOURCE_DIR "/testdata/esso-osaka/campaign/campaign.ini"
#define DEG (M_PI / 180)

static char tmp[512];

static const char *tpath(const char *name)
{
	static char p[1024];
	snprintf(p, sizeof p, "%s/%s", tmp, name);
	return p;
}

/* ---- the hooks ---- */

static void test_run_log(const pmm_campaign *c, const pmm_campaign_fit *f)
{
	int seen[6] = {0};
	for (size_t i = 0; i < c->nrun; i++) {
		int m = c->run[i].mode - 'A';
		if (seen[m]++)
			continue;
		pmm_error e = {0};
		pmm_run_log *log = NULL;
		pmm_run_result a, b;
		CHECK(pmm_analysis_log_read(c, &c->run[i], &log, &e) == PMM_OK, "%s", e.text);
		CHECK(pmm_analysis_run_log(c, &c->run[i], log, NULL, &a, &e) == PMM_OK, "%s", e.text);
		CHECK(!memcmp(&a, &f->run[i], sizeof a), "run %s: the in-memory analysis is pmm_analysis_run's",
		      c->run[i].id);
		pmm_run_perturbation p = {0};
		p.omega = f->run[i].omega;
		CHECK(pmm_analysis_run_log(c, &c->run[i], log, &p, &b, &e) == PMM_OK, "%s", e.text);
		if (pmm_mode_is_dynamic(c->run[i].mode))
			CHECK(b.Y.in == a.Y.in && b.N.out == a.N.out && b.omega == a.omega,
			      "run %s: the measured frequency given = searched", c->run[i].id);
		pmm_analysis_log_free(log);
	}
}

static void test_refit(const pmm_campaign *c, const pmm_campaign_fit *f)
{
	pmm_campaign_fit_opts o;
	pmm_campaign_fit_default(&o);
	pmm_error e = {0};
	for (size_t k = 0; k < f->ncond; k++) {
		size_t n = pmm_campaign_fit_ncoef(f, k);
		double *b = malloc((n + 1) * sizeof *b), *b2 = malloc((n + 1) * sizeof *b2);
		CHECK(pmm_campaign_fit_refit(c, &o, f, k, f->run, b, &e) == PMM_OK, "%s", e.text);
		/* the values the fit stored in the model, in the same order */
		const pmm_fit_condition *fc = &f->cond[k];
		size_t q = 0;
		for (int eq = 0; eq < 3; eq++)
			for (int s = 0; s < fc->nstage[eq]; s++) {
				const pmm_fit_stage *fs = &fc->stage[eq][s];
				const pmm_regress_result *r = pmm_campaign_fit_stage_result(fs);
				for (size_t j = 0, idx = 0; j < fs->design->p; j++)
					if (fs->chosen[j]) {
						CHECK_NEAR(b[q], r->coef[idx].value, 1e-9 * fabs(r->coef[idx].value) + 1e-13);
						q++;
						idx++;
					}
			}
		CHECK(q == n, "%zu of %zu", q, n);
		/* a run changed and put back: the cached rows give the same */
		pmm_fit_rows *rw = NULL;
		CHECK(pmm_campaign_fit_rows_new(c, &o, f, k, f->run, &rw, &e) == PMM_OK, "%s", e.text);
		for (size_t i = 0; i < c->nrun; i++)
			if (!f->run[i].flags && pmm_mode_is_dynamic(f->run[i].mode) &&
			    pmm_condition_has_run(&f->run[i], fc->h_T, fc->Fn)) {
				pmm_run_result r2 = f->run[i];
				r2.yaw_amp *= 2;
				r2.motion.sway.a[1] *= 1.5;
				pmm_campaign_fit_rows_update(rw, &r2, i);
				pmm_campaign_fit_rows_restore(rw, i);
				break;
			}
		CHECK(pmm_campaign_fit_rows_solve(rw, f->run, b2, &e) == PMM_OK, "%s", e.text);
		CHECK(!memcmp(b, b2, n * sizeof *b), "cached rows = refit, condition %zu", k);
		pmm_campaign_fit_rows_free(rw);
		free(b);
		free(b2);
	}
}

/* ---- one input at a time, against hand calculations ---- */

static pmm_unc_result *run_spec(const pmm_campaign *c, const pmm_unc_spec *sp, size_t ndraws)
{
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	pmm_unc_opts o;
	pmm_unc_opts_default(&o);
	o.ndraws = ndraws;
	o.nthreads = 2;
	pmm_unc_result *r = NULL;
	pmm_error e = {0};
	int st = pmm_uncertainty_run(c, sp, &fo, &o, &r, &e);
	CHECK(st == PMM_OK, "uncertainty: %s", e.text);
	return r;
}

/* The largest |contrib / value / expected - 1| over the static-stage
 * coefficients of the equations in eqmask, and the largest contribution
 * of the others relative to their value. */
static void static_ratio(const pmm_unc_result *r, int id, unsigned eqmask, double expected, double *worst,
			 double *other)
{
	*worst = 0;
	*other = 0;
	for (size_t i = 0; i < r->ncoef; i++) {
		const pmm_unc_coef *u = &r->coef[i];
		if (strcmp(u->stage, "static") || fabs(u->value) < 1e-6)
			continue;
		double q = u->contrib[id] / fabs(u->value);
		if (eqmask & (1u << u->eq))
			*worst = fmax(*worst, fabs(q / expected - 1));
		else
			*other = fmax(*other, q);
	}
}

static void test_hand(const pmm_campaign *c)
{
	double worst, other;
	/* every input on its own: each is moved alone by the linear method, so
	 * one computation with all of them gives each one's contribution */
	pmm_unc_spec sp;
	pmm_unc_spec_default(&sp);
	sp.in[PMM_UNC_SPEED] = (pmm_unc_input){.set = 1, .u = 0.01, .basis = PMM_UNC_OF_READING};
	sp.in[PMM_UNC_LPP] = (pmm_unc_input){.set = 1, .u = 0.01, .basis = PMM_UNC_OF_READING};
	sp.in[PMM_UNC_Y] = (pmm_unc_input){.set = 1, .u = 0.01, .basis = PMM_UNC_OF_READING};
	sp.in[PMM_UNC_MASS] = (pmm_unc_input){.set = 1, .u = 0.01, .basis = PMM_UNC_OF_READING};
	sp.in[PMM_UNC_TIMING] = (pmm_unc_input){.set = 1, .u = 0.02, .basis = PMM_UNC_ABSOLUTE};
	pmm_unc_result *r = run_spec(c, &sp, 0);
	if (!r)
		return;
	/* 1 % speed: prime forces ~ 1/U^2, static states (sin beta, delta, eta)
	 * free of U: (1/0.99^2 - 1/1.01^2)/2 = 2.0003 % */
	const double two = (1 / (0.99 * 0.99) - 1 / (1.01 * 1.01)) / 2;
	static_ratio(r, PMM_UNC_SPEED, 7, two, &worst, &other);
	CHECK(worst < 1e-6, "1 %% speed bias: every static derivative by 2 %% (worst off by %.3g)", worst);
	for (size_t i = 0; i < r->nrun; i++) {
		const pmm_unc_run *ur = &r->run[i];
		if (c->run[ur->run].mode == 'A' && fabs(ur->value[3]) > 1e-4)
			CHECK_REL(ur->contrib[3][PMM_UNC_SPEED], two * fabs(ur->value[3]), 1e-6);
	}
	for (size_t i = 0; i < r->ncoef; i++) {
		const pmm_unc_coef *u = &r->coef[i];
		double b2 = 0;
		for (int s = 0; s < PMM_UNC_COUNT; s++)
			b2 += u->contrib[s] * u->contrib[s];
		CHECK(fabs(u->bias - sqrt(b2)) <= 1e-14 * u->bias && fabs(u->u - hypot(u->bias, u->precision)) <= 1e-15 * u->u &&
		      u->U == 2 * u->u, "bias, u, U of coefficient %zu", i);
	}

	/* Lpp 1 %: X', Y' ~ 1/L^2, N' ~ 1/L^3 */
	static_ratio(r, PMM_UNC_LPP, 3, two, &worst, &other);
	CHECK(worst < 1e-6, "1 %% Lpp: X, Y static derivatives by 2 %% (worst off by %.3g)", worst);
	static_ratio(r, PMM_UNC_LPP, 4, (1 / pow(0.99, 3) - 1 / pow(1.01, 3)) / 2, &worst, &other);
	CHECK(worst < 1e-6, "1 %% Lpp: N static derivatives by 3 %% (worst off by %.3g)", worst);

	/* Y calibration 1 % of reading: Y's static derivatives by 1 %, X and N not at all */
	static_ratio(r, PMM_UNC_Y, 2, 0.01, &worst, &other);
	CHECK(worst < 1e-9 && other == 0, "Y calibration: Y by 1 %% (off by %.3g), X, N by %.3g", worst, other);

	/* 1 % of the mass: the removed inertia m v. moves Y'v. by 0.01 m' and
	 * leaves the static stage alone */
	const double mp = c->ship.mass / (0.5 * c->ship.rho * pow(c->ship.lpp, 3));
	int found = 0;
	for (size_t i = 0; i < r->ncoef; i++) {
		const pmm_unc_coef *u = &r->coef[i];
		char t[64];
		pmm_term_string(&u->term, t, sizeof t);
		if (!strcmp(u->stage, "static"))
			CHECK(u->contrib[PMM_UNC_MASS] < 1e-12, "static %s moved by the mass", t);
		if (u->eq == PMM_EQ_Y && !strcmp(t, "v.") && u->cond == 0) {
			CHECK_REL(u->contrib[PMM_UNC_MASS], 0.01 * mp, 0.05);
			found = 1;
		}
	}
	CHECK(found, "Y'v. in the deep condition");

	/* a timing error tau rotates the logged force's first harmonics by w tau
	 * against the motion; the inertia, computed from the motion, is not
	 * rotated: in pure sway the logged Y holds Y_hydro - m v., whose in-phase
	 * component is in + m' v.'a */
	int nrot = 0;
	for (size_t i = 0; i < r->nrun; i++) {
		const pmm_unc_run *ur = &r->run[i];
		const pmm_run_result *rr = &r->fit->run[ur->run];
		if (rr->mode != 'C')
			continue;
		double wt = rr->omega * 0.02;
		/* (in, out) turned by +-w tau: the half difference is sin(w tau) times the other */
		CHECK_REL(ur->contrib[4][PMM_UNC_TIMING], sin(wt) * fabs(ur->value[5]), 0.02);
		CHECK_REL(ur->contrib[5][PMM_UNC_TIMING], sin(wt) * fabs(ur->value[4] + mp * rr->vdot_amp), 0.02);
		CHECK(ur->contrib[3][PMM_UNC_TIMING] < 1e-3 * fabs(ur->value[5]), "the mean stays");
		nrot++;
	}
	CHECK(nrot > 0, "pure sway runs");
	pmm_unc_result_free(r);
}

/* ---- the regression's scatter alone ---- */

static void test_regression_only(const pmm_campaign *c)
{
	pmm_unc_spec sp;
	pmm_unc_spec_default(&sp);
	pmm_unc_result *r = run_spec(c, &sp, 0);
	if (!r)
		return;
	CHECK(r->precision_method == PMM_UNC_PREC_REGRESSION, "no repeats in the shipped campaign");
	size_t nstatic = 0;
	for (size_t i = 0; i < r->ncoef; i++) {
		const pmm_unc_coef *u = &r->coef[i];
		CHECK(u->bias == 0 && u->u == u->precision, "nothing but the precision");
		if (strcmp(u->stage, "dynamic")) {
			CHECK_REL(u->precision, u->fit_se, 1e-9);
			nstatic++;
		} else {
			CHECK(u->precision >= u->fit_se * (1 - 1e-9), "the held static terms add to the dynamic SE");
		}
	}
	CHECK(nstatic > 10, "%zu static coefficients", nstatic);
	/* the whole matrix: that of pmm mc's covariance draws */
	for (size_t k = 0; k < r->ncond; k++) {
		if (!r->cond_n[k])
			continue;
		pmm_mc_source *s = NULL;
		pmm_error e = {0};
		CHECK(pmm_mc_source_covariance(r->fit, k, &s, &e) == PMM_OK, "%s", e.text);
		size_t n = pmm_mc_source_ncoef(s);
		CHECK(n == r->cond_n[k], "%zu coefficients", n);
		double *cv = malloc(n * n * sizeof *cv);
		pmm_mc_source_covariance_matrix(s, cv);
		double worst = 0;
		for (size_t a = 0; a < n; a++)
			for (size_t b = 0; b < n; b++)
				worst = fmax(worst, fabs(cv[a * n + b] - r->cov[k][a * n + b]) /
						     sqrt(cv[a * n + a] * cv[b * n + b]));
		CHECK(worst < 1e-8, "condition %zu: the precision is pmm mc's covariance (%.3g)", k, worst);
		/* and pmm mc then draws from the combined one */
		CHECK(pmm_unc_to_mc_source(r, k, s, &e) == PMM_OK, "%s", e.text);
		free(cv);
		pmm_mc_source_free(s);
	}
	pmm_unc_result_free(r);
}

/* ---- the water table and the reader ---- */

static void test_water_and_spec(void)
{
	double rho, d;
	/* UNESCO 1981 / ITTC 7.5-02-01-03: fresh 15 C 999.1026, 20 C 998.2063; sea (35 g/kg) 15 C 1025.9728 */
	CHECK(pmm_unc_water_density(15, 0, &rho, &d) == PMM_OK, "fresh");
	CHECK_NEAR(rho, 999.1026, 0.01);
	CHECK_NEAR(d, -0.1510, 0.002);
	pmm_unc_water_density(20, 0, &rho, NULL);
	CHECK_NEAR(rho, 998.2063, 0.01);
	pmm_unc_water_density(15, 35, &rho, &d);
	CHECK_NEAR(rho, 1025.9728, 0.01);
	double r1, r2;
	pmm_unc_water_density(14.999, 35, &r1, NULL);
	pmm_unc_water_density(15.001, 35, &r2, NULL);
	CHECK_NEAR(d, (r2 - r1) / 0.002, 1e-5);
	CHECK(pmm_unc_water_density(45, 0, &rho, NULL) == PMM_ERANGE, "outside the table");

	pmm_unc_spec s;
	pmm_unc_spec_default(&s);
	pmm_error e = {0};
	CHECK(pmm_unc_spec_set(&s, "Y", "0.25 % of reading, rectangular, per run", "f", 3, &e) == PMM_OK, "%s", e.text);
	CHECK(s.in[PMM_UNC_Y].basis == PMM_UNC_OF_READING && s.in[PMM_UNC_Y].u == 0.0025 &&
	      s.in[PMM_UNC_Y].dist == PMM_UNC_RECTANGULAR && s.in[PMM_UNC_Y].per_run, "Y");
	CHECK(pmm_unc_spec_set(&s, "N", "0.1 % of range 5 kN*m", "f", 4, &e) == PMM_OK, "%s", e.text);
	CHECK_NEAR(s.in[PMM_UNC_N].u, 5.0, 1e-12);
	CHECK(!s.in[PMM_UNC_N].per_run && s.in[PMM_UNC_N].dist == PMM_UNC_NORMAL, "defaults: normal, bias");
	CHECK(pmm_unc_spec_set(&s, "drift", "0.05 deg", "f", 5, &e) == PMM_OK, "%s", e.text);
	CHECK_NEAR(s.in[PMM_UNC_DRIFT].u, 0.05 * DEG, 1e-15);
	CHECK(pmm_unc_spec_set(&s, "timing", "2 ms, normal", "f", 6, &e) == PMM_OK, "%s", e.text);
	CHECK_NEAR(s.in[PMM_UNC_TIMING].u, 0.002, 1e-15);
	CHECK(pmm_unc_spec_set(&s, "drift", "1 %", "f", 7, &e) == PMM_EPARSE && e.line == 7 &&
	      strstr(e.text, "drift"), "a %% of reading for an angle offset: %s", e.text);
	CHECK(pmm_unc_spec_set(&s, "speed", "0.1 %, gaussian", "f", 8, &e) == PMM_EPARSE &&
	      strstr(e.text, "gaussian"), "unknown word: %s", e.text);
	CHECK(pmm_unc_spec_set(&s, "sped", "0.1 %", "f", 9, &e) == PMM_EPARSE && strstr(e.text, "known keys"),
	      "unknown key: %s", e.text);
	CHECK(pmm_unc_spec_set(&s, "speed", "-1 mm/s", "f", 10, &e) == PMM_EPARSE, "negative");
	CHECK(pmm_unc_spec_set(&s, "temperature", "0.2 K", "f", 11, &e) == PMM_OK, "%s", e.text);
	CHECK(pmm_unc_spec_check(&s, &e) == PMM_EDATA && strstr(e.text, "water_temperature"), "%s", e.text);
	CHECK(pmm_unc_spec_set(&s, "water_temperature", "18 C", "f", 12, &e) == PMM_OK, "%s", e.text);
	CHECK(pmm_unc_spec_check(&s, &e) == PMM_OK, "%s", e.text);
	CHECK(pmm_unc_spec_read(PMM_SOURCE_DIR "/testdata/esso-osaka/uncertainty.ini", &s, &e) == PMM_OK, "%s",
	      e.text);
}

/* ---- repeats ---- */

static void test_repeats(const pmm_campaign *c)
{
	pmm_repeat_tol t;
	pmm_repeats_tol_default(&t);
	pmm_run a = c->run[0], b = a;
	CHECK(pmm_repeats_match(&a, &b, &t), "a run repeats itself");
	b.speed *= 1.004;
	b.drift += 0.05 * DEG;
	CHECK(pmm_repeats_match(&a, &b, &t), "within the tolerances");
	b.drift += 0.1 * DEG;
	CHECK(!pmm_repeats_match(&a, &b, &t), "drift off by 0.15 deg");
	snprintf(a.repeat, sizeof a.repeat, "p1");
	snprintf(b.repeat, sizeof b.repeat, "p1");
	CHECK(pmm_repeats_match(&a, &b, &t), "marked in the runs list: the mark decides");
	b = a;
	snprintf(b.repeat, sizeof b.repeat, "p2");
	CHECK(!pmm_repeats_match(&a, &b, &t), "another mark");
	b.mode = 'B';
	snprintf(b.repeat, sizeof b.repeat, "p1");
	CHECK(!pmm_repeats_match(&a, &b, &t), "a mark across modes");
	size_t *g = malloc(c->nrun * sizeof *g);
	CHECK(pmm_repeats_find(c, &t, NULL, g) == 0, "the shipped campaign has no repeats");
	free(g);
}

int main(void)
{
	if (test_tmpdir_make(tmp, sizeof tmp, "uncertainty"))
		return 1;
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	CHECK(pmm_campaign_read(CAMPAIGN, &c, &e) == PMM_OK, "%s", e.text);
	/* the deep-water conditions only: a third of the cost, every mode */
	size_t keep = 0;
	for (size_t i = 0; c && i < c->nrun; i++)
		if (c->run[i].h_T > 10)
			c->run[keep++] = c->run[i];
	if (c)
		c->nrun = keep;
	pmm_campaign_fit_opts o;
	pmm_campaign_fit_default(&o);
	pmm_campaign_fit *f = NULL;
	CHECK(pmm_campaign_fit_run(c, &o, &f, &e) == PMM_OK, "%s", e.text);
	if (c && f) {
		test_run_log(c, f);
		test_refit(c, f);
		test_hand(c);
		test_regression_only(c);
		test_repeats(c);
	}
	test_water_and_spec();
	(void)tpath;
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	test_tmpdir_done(tmp);
	return CHECK_DONE();
}
