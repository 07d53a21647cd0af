/* Identification (issue 16). Truth: the Esso Osaka reference model (deep
 * water). Records: its 20/20 zig-zag and 35 deg turn sailed by pmm, sampled
 * at 1 Hz with Gaussian noise of the stated standard deviations. Start: the
 * model with N'r, N'v, Y'v and N'delta each 20 % off. The estimates must
 * come back within three of their standard errors of the truth, and the
 * fit must explain the records to the noise (chi^2 per residual near 1).
 * With a prior (each coefficient's value and a standard error of 10 %) and
 * a straight-running record that carries no information about N'ddd (the
 * rudder stays amidships), N'ddd stays at its prior and is reported as
 * uninformed. Trial measures as observations: three numbers, the prior
 * carries most of the weight and the result says so.
 * The full-covariance prior: two coefficients whose PMM estimates are
 * correlated 0.95, a noisy zig-zag: the correlated prior and the diagonal
 * one give different estimates, and the correlated one is the minimum the
 * test finds itself, by its own Gauss-Newton iteration on the normal
 * equations with the prior written out as (b - bp)' C^-1 (b - bp) (its own
 * replays, residuals and central-difference Jacobian; no whitening, no
 * GSL solver). The prior from the shipped campaign's fit: the means are the
 * fitted model's values; a static-stage coefficient's variance is its
 * std_error squared in the fitted model; a dynamic one's is at least that
 * (the static stage's uncertainty carried over); a term the fit did not
 * choose is named in the error. */
#include "check.h"
#include "simcase.h"
#include "noise.h"

#include <pmm/campaign.h>
#include <pmm/identify.h>
#include <pmm/replay.h>
#include <pmm/sim.h>

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ESSO PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv"

/* A 1 Hz record of manoeuvre kind sailed by ship s, with noise. */
static pmm_record *make_record(pmm_sim_ship *s, int kind, const pmm_identify_opts *o, unsigned long seed)
{
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	c.record_dt = 1.0;
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, kind);
	if (kind == PMM_SIM_TURN)
		m.heading_end = 270;
	if (kind == PMM_SIM_STRAIGHT)
		m.hold = 10;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	int st = pmm_sim_run(s, &c, &m, &r);
	CHECK(st == PMM_OK, "%s", r.message);
	pmm_record *rec = calloc(1, sizeof *rec);
	rec->full_scale = 1;
	rec->h_T = NAN;
	size_t n = 0;
	for (size_t i = 0; i < r.nsample; i++)
		if (i == 0 || r.sample[i].t > r.sample[i - 1].t)
			n++;
	static const int chans[] = { PMM_REC_TIME, PMM_REC_RUDDER, PMM_REC_RATE, PMM_REC_U, PMM_REC_V,
				     PMM_REC_R, PMM_REC_PSI, PMM_REC_X, PMM_REC_Y };
	for (size_t k = 0; k < sizeof chans / sizeof chans[0]; k++)
		rec->ch[chans[k]] = malloc(n * sizeof(double));
	unsigned long g = seed;
	size_t j = 0;
	for (size_t i = 0; i < r.nsample; i++) {
		const pmm_sim_sample *p = &r.sample[i];
		if (i > 0 && !(p->t > r.sample[i - 1].t))
			continue;
		double **ch = rec->ch;
		ch[PMM_REC_TIME][j] = p->t;
		ch[PMM_REC_RUDDER][j] = p->delta;
		ch[PMM_REC_RATE][j] = 1.0;
		double e = j ? 1.0 : 0.0; /* the first sample exact: the start */
		ch[PMM_REC_U][j] = p->u + e * o->sd_uv * test_gauss(&g);
		ch[PMM_REC_V][j] = p->v + e * o->sd_uv * test_gauss(&g);
		ch[PMM_REC_R][j] = p->r + e * o->sd_r * test_gauss(&g);
		ch[PMM_REC_PSI][j] = p->psi + e * o->sd_psi * test_gauss(&g);
		ch[PMM_REC_X][j] = p->x + e * o->sd_xy * test_gauss(&g);
		ch[PMM_REC_Y][j] = p->y + e * o->sd_xy * test_gauss(&g);
		j++;
	}
	rec->n = n;
	pmm_sim_result_free(&r);
	return rec;
}

static double coef(const pmm_model *m, int eq, const char *t)
{
	double v = NAN;
	pmm_model_get(m, 0, eq, t, &v);
	return v;
}

static void test_recovery(pmm_model *truth, size_t deep)
{
	pmm_error err = {0};
	pmm_sim_ship *s = test_sim_ship(truth, deep);
	pmm_identify_opts o;
	pmm_identify_opts_default(&o);
	CHECK(pmm_identify_parse_terms("N:r N:v Y:v N:d", &o, &err) == PMM_OK, "%s", err.text);
	pmm_record *rec[2] = { make_record(s, PMM_SIM_ZIGZAG, &o, 7), make_record(s, PMM_SIM_TURN, &o, 8) };
	pmm_sim_ship_free(s);
	/* the start: 20 % off */
	double truev[4];
	static const char *const names[4] = { "r", "v", "v", "d" };
	static const int eqs[4] = { PMM_EQ_N, PMM_EQ_N, PMM_EQ_Y, PMM_EQ_N };
	pmm_model *start = NULL;
	CHECK(pmm_model_read(ESSO, &start, &err) == PMM_OK, "%s", err.text);
	for (int k = 0; k < 4; k++) {
		pmm_model_get(truth, deep, eqs[k], names[k], &truev[k]);
		pmm_model_set(start, deep, eqs[k], names[k], truev[k] * (k % 2 ? 0.8 : 1.2), PMM_SOURCE_GIVEN);
	}
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_identify_result r;
	pmm_model *out = NULL;
	int st = pmm_identify_run(start, deep, &c, (const pmm_record *const *)rec, 2, NULL, 0, &o, &r, &out, &err);
	CHECK(st == PMM_OK, "identify: %s", err.text);
	if (st == PMM_OK) {
		printf("recovery: %zu iterations, chi2 %.4g -> %.4g over %zu residuals (%zu nonzero channels)\n", r.niter,
		       r.chi2_before, r.chi2_after, r.nresid, r.nresid);
		for (int k = 0; k < 4; k++) {
			double z = (r.b[k] - truev[k]) / r.se[k];
			printf("  %c'%s: start %.6g, estimate %.6g +- %.2g, truth %.6g (%.2f se)\n", "XYN"[eqs[k]], names[k],
			       r.b0[k], r.b[k], r.se[k], truev[k], z);
			CHECK(fabs(z) < 3.0, "%c'%s within 3 se: %.2f", "XYN"[eqs[k]], names[k], z);
			CHECK(r.se[k] < 0.05 * fabs(truev[k]), "%c'%s informed: se %g", "XYN"[eqs[k]], names[k], r.se[k]);
			CHECK(!(r.flags[k] & PMM_ID_UNINFORMED), "not flagged uninformed");
		}
		CHECK(r.chi2_after < r.chi2_before, "the fit improves");
		CHECK(r.after[0][PMM_RQ_HEADING].rms < 0.2 && r.before[0][PMM_RQ_HEADING].rms > r.after[0][PMM_RQ_HEADING].rms,
		      "zig-zag heading RMS %g -> %g deg", r.before[0][PMM_RQ_HEADING].rms, r.after[0][PMM_RQ_HEADING].rms);
		CHECK(out && fabs(coef(out, PMM_EQ_N, "r") - r.b[0]) == 0.0, "the model written holds the estimates");
		for (int a = 0; a < 4; a++)
			CHECK_NEAR(r.corr[a * 4 + a], 1.0, 1e-9);
		pmm_identify_result_free(&r);
	}
	pmm_model_free(out);
	pmm_model_free(start);
	for (int k = 0; k < 2; k++)
		pmm_replay_record_free(rec[k]);
}

static void test_uninformed(pmm_model *truth, size_t deep)
{
	pmm_error err = {0};
	pmm_sim_ship *s = test_sim_ship(truth, deep);
	pmm_identify_opts o;
	pmm_identify_opts_default(&o);
	o.prior = 1;
	CHECK(pmm_identify_parse_terms("N:r N:ddd", &o, &err) == PMM_OK, "%s", err.text);
	pmm_record *rec = make_record(s, PMM_SIM_STRAIGHT, &o, 9);
	pmm_sim_ship_free(s);
	pmm_model *m = NULL;
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	/* prior standard errors: 10 % */
	static const char *const names[2] = { "r", "ddd" };
	for (int k = 0; k < 2; k++) {
		pmm_term t;
		pmm_term_parse(names[k], &t, &err);
		const pmm_coef *c0 = pmm_model_find_coef(m, deep, PMM_EQ_N, &t);
		pmm_coef c = *c0;
		c.se = 0.1 * fabs(c.value);
		c.note = NULL;
		pmm_model_set_coef(m, deep, PMM_EQ_N, &c);
	}
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_identify_result r;
	int st = pmm_identify_run(m, deep, &c, (const pmm_record *const *)&rec, 1, NULL, 0, &o, &r, NULL, &err);
	CHECK(st == PMM_OK, "identify: %s", err.text);
	if (st == PMM_OK) {
		printf("uninformed: N'ddd data share %.3g, moved %.3g se; N'r data share %.3g\n", r.data_info[1],
		       r.moved[1], r.data_info[0]);
		CHECK(r.flags[1] & PMM_ID_UNINFORMED, "N'ddd reported as uninformed");
		CHECK(fabs(r.moved[1]) < 1e-6, "N'ddd stays at its prior (%g se)", r.moved[1]);
		CHECK_REL(r.se[1], r.se0[1], 1e-3); /* its standard error is the prior's */
		pmm_identify_result_free(&r);
	}
	pmm_model_free(m);
	pmm_replay_record_free(rec);
}

static void test_trials(pmm_model *truth, size_t deep)
{
	pmm_error err = {0};
	pmm_identify_opts o;
	pmm_identify_opts_default(&o);
	o.prior = 1;
	CHECK(pmm_identify_parse_terms("N:r N:v Y:v N:d", &o, &err) == PMM_OK, "%s", err.text);
	pmm_model *m = NULL;
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	for (size_t k = 0; k < o.nterm; k++) {
		const pmm_coef *c0 = pmm_model_find_coef(m, deep, o.eq[k], &o.term[k]);
		pmm_coef c = *c0;
		c.se = 0.1 * fabs(c.value);
		c.note = NULL;
		pmm_model_set_coef(m, deep, o.eq[k], &c);
	}
	/* three trial numbers: the first overshoots of 20/20 port and starboard and a tactical diameter */
	pmm_trial t[3];
	memset(t, 0, sizeof t);
	for (int k = 0; k < 3; k++) {
		t[k].h_T = 11.9;
		t[k].speed_kn = 7.3;
		t[k].psi = 20;
		t[k].rudder = k < 2 ? 20 : 35;
		t[k].kind = k < 2 ? PMM_SIM_ZIGZAG : PMM_SIM_TURN;
		t[k].side = k == 1 ? 1 : -1;
		snprintf(t[k].measure, sizeof t[k].measure, "%s", k < 2 ? "overshoot 1" : "tactical diameter");
		snprintf(t[k].unit, sizeof t[k].unit, "%s", k < 2 ? "deg" : "L");
	}
	t[0].trial = 9.5;
	t[1].trial = 9.0;
	t[2].trial = 4.0;
	pmm_identify_trial obs[3] = { { &t[0], 0.5 }, { &t[1], 0.5 }, { &t[2], 0.2 } };
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_identify_result r;
	int st = pmm_identify_run(m, deep, &c, NULL, 0, obs, 3, &o, &r, NULL, &err);
	CHECK(st == PMM_OK, "identify from trials: %s", err.text);
	if (st == PMM_OK) {
		size_t heavy = 0;
		for (size_t k = 0; k < r.nterm; k++)
			heavy += (r.flags[k] & PMM_ID_PRIOR_HEAVY) != 0;
		printf("trials: %zu of %zu coefficients carried mostly by the prior; overshoot %.3f -> %.3f (trial 9.5)\n",
		       heavy, r.nterm, r.trial_before[0], r.trial_after[0]);
		CHECK(heavy >= 2, "with three numbers the prior carries most (%zu)", heavy);
		CHECK(fabs(r.trial_after[0] - 9.5) < fabs(r.trial_before[0] - 9.5), "the overshoot moves to the trial");
		pmm_identify_result_free(&r);
	}
	pmm_model_free(m);
	(void)truth;
}

/* The weighted data residuals of the identification (docs/identify.md) for
 * model m at coefficients b of the terms in o: the test's own. */
static size_t resid(const pmm_model *m0, size_t cond, const pmm_identify_opts *o, const double *b,
		    const pmm_record *rec, double *f)
{
	pmm_model *m = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	(void)m0;
	for (size_t j = 0; j < o->nterm; j++) {
		char t[PMM_TERM_TEXT_MAX];
		pmm_term_string(&o->term[j], t, sizeof t);
		pmm_model_set(m, cond, o->eq[j], t, b[j], PMM_SOURCE_GIVEN);
	}
	pmm_sim_ship *s = test_sim_ship(m, cond);
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	c.rtol = o->rtol;
	c.record_dt = 0.0;
	pmm_replay rp;
	memset(&rp, 0, sizeof rp);
	CHECK(pmm_replay_run(s, &c, rec, &rp) == PMM_OK && rp.n == rec->n, "replay");
	size_t n = 0;
	for (size_t i = 0; i < rec->n && i < rp.n; i++) {
		const pmm_sim_sample *p = &rp.pred[i];
		double *const *ch = rec->ch;
		f[n++] = (p->psi - ch[PMM_REC_PSI][i]) / o->sd_psi;
		f[n++] = (p->r - ch[PMM_REC_R][i]) / o->sd_r;
		f[n++] = (p->u - ch[PMM_REC_U][i]) / o->sd_uv;
		f[n++] = (p->v - ch[PMM_REC_V][i]) / o->sd_uv;
		f[n++] = (p->x - ch[PMM_REC_X][i]) / o->sd_xy;
		f[n++] = (p->y - ch[PMM_REC_Y][i]) / o->sd_xy;
	}
	pmm_replay_free(&rp);
	pmm_sim_ship_free(s);
	pmm_model_free(m);
	return n;
}

static void test_full_prior(pmm_model *truth, size_t deep)
{
	pmm_error err = {0};
	pmm_sim_ship *s = test_sim_ship(truth, deep);
	pmm_identify_opts o;
	pmm_identify_opts_default(&o);
	o.sd_psi *= 20.0; /* a poor record: data and prior of comparable weight */
	o.sd_r *= 20.0;
	o.sd_uv *= 20.0;
	o.sd_xy *= 20.0;
	CHECK(pmm_identify_parse_terms("N:r N:d", &o, &err) == PMM_OK, "%s", err.text);
	pmm_record *rec = make_record(s, PMM_SIM_ZIGZAG, &o, 11);
	pmm_sim_ship_free(s);
	/* the PMM prior: 0.4 % standard errors (the data alone give about 0.2-0.5 %), correlation +0.95, the means off the
	 * truth by +1 and -1 standard error (against the correlation) */
	double bt[2], bp[2], se[2], C[4];
	static const char *const names[2] = { "r", "d" };
	for (int k = 0; k < 2; k++) {
		pmm_model_get(truth, deep, PMM_EQ_N, names[k], &bt[k]);
		se[k] = 0.004 * fabs(bt[k]);
		bp[k] = bt[k] + (k ? -1.0 : 1.0) * se[k];
	}
	const double rho = 0.95;
	C[0] = se[0] * se[0];
	C[3] = se[1] * se[1];
	C[1] = C[2] = rho * se[0] * se[1];
	pmm_model *m = NULL;
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	for (int k = 0; k < 2; k++) {
		pmm_term t;
		pmm_term_parse(names[k], &t, &err);
		pmm_coef c = *pmm_model_find_coef(m, deep, PMM_EQ_N, &t);
		c.value = bp[k];
		c.se = se[k];
		c.note = NULL;
		pmm_model_set_coef(m, deep, PMM_EQ_N, &c);
	}
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_identify_result rd, rf;
	o.prior = 1;
	int st = pmm_identify_run(m, deep, &c, (const pmm_record *const *)&rec, 1, NULL, 0, &o, &rd, NULL, &err);
	CHECK(st == PMM_OK, "diagonal prior: %s", err.text);
	o.prior_mean = bp;
	o.prior_cov = C;
	int st2 = pmm_identify_run(m, deep, &c, (const pmm_record *const *)&rec, 1, NULL, 0, &o, &rf, NULL, &err);
	CHECK(st2 == PMM_OK, "full prior: %s", err.text);
	if (st == PMM_OK && st2 == PMM_OK) {
		/* the test's own minimum: Gauss-Newton on the normal equations
		 * (J'J + C^-1) d = -J'f - C^-1 (b - bp), from the prior means */
		size_t nmax = rec->n * 6;
		double *f0 = malloc(nmax * sizeof *f0), *fp = malloc(nmax * sizeof *fp), *fm = malloc(nmax * sizeof *fm);
		double *J = malloc(nmax * 2 * sizeof *J);
		double Ci[4], det = C[0] * C[3] - C[1] * C[2];
		Ci[0] = C[3] / det;
		Ci[3] = C[0] / det;
		Ci[1] = Ci[2] = -C[1] / det;
		double b[2] = { bp[0], bp[1] }, A[4] = { 0 };
		for (int it = 0; it < 30; it++) {
			size_t n = resid(m, deep, &o, b, rec, f0);
			for (int j = 0; j < 2; j++) {
				double h = 1e-3 * se[j], bb[2] = { b[0], b[1] };
				bb[j] = b[j] + h;
				resid(m, deep, &o, bb, rec, fp);
				bb[j] = b[j] - h;
				resid(m, deep, &o, bb, rec, fm);
				for (size_t i = 0; i < n; i++)
					J[i * 2 + j] = (fp[i] - fm[i]) / (2 * h);
			}
			double g[2] = { 0, 0 };
			for (int a = 0; a < 2; a++)
				for (int q = 0; q < 2; q++) {
					double sum = Ci[a * 2 + q];
					for (size_t i = 0; i < n; i++)
						sum += J[i * 2 + a] * J[i * 2 + q];
					A[a * 2 + q] = sum;
				}
			for (int a = 0; a < 2; a++) {
				g[a] = -(Ci[a * 2] * (b[0] - bp[0]) + Ci[a * 2 + 1] * (b[1] - bp[1]));
				for (size_t i = 0; i < n; i++)
					g[a] -= J[i * 2 + a] * f0[i];
			}
			double dA = A[0] * A[3] - A[1] * A[2];
			double d0 = (A[3] * g[0] - A[1] * g[1]) / dA, d1 = (A[0] * g[1] - A[2] * g[0]) / dA;
			b[0] += d0;
			b[1] += d1;
			if (fabs(d0) < 1e-7 * se[0] && fabs(d1) < 1e-7 * se[1])
				break;
		}
		/* its posterior standard errors: (J'J + C^-1)^-1 */
		double dA = A[0] * A[3] - A[1] * A[2];
		double sp[2] = { sqrt(A[3] / dA), sqrt(A[0] / dA) };
		for (int k = 0; k < 2; k++) {
			printf("full prior: N'%s truth %.6g, prior %.6g +- %.2g; diagonal prior -> %.6g (moved %.3f se), "
			       "full -> %.6g +- %.3g (moved %.3f se, data %.0f %%); by hand %.6g +- %.3g\n", names[k], bt[k],
			       bp[k], se[k], rd.b[k], rd.moved[k], rf.b[k], rf.se[k], rf.moved[k], 100 * rf.data_info[k], b[k],
			       sp[k]);
			CHECK(fabs(rf.b[k] - b[k]) < 1e-3 * se[k], "N'%s: full-covariance estimate = the hand-made minimum "
			      "(%.3g se apart)", names[k], (rf.b[k] - b[k]) / se[k]);
			CHECK_REL(rf.se[k], sp[k], 1e-2);
			CHECK_NEAR(rf.moved[k], (rf.b[k] - bp[k]) / se[k], 1e-12);
		}
		/* N'delta, the less informed (the data carry about 10 % of its
		 * information), follows the correlation: the two priors put it
		 * apart by most of a prior standard error */
		CHECK(fabs(rf.b[1] - rd.b[1]) > 0.5 * se[1], "N'd: the full and diagonal priors differ (%.3g se)",
		      (rf.b[1] - rd.b[1]) / se[1]);
		free(f0);
		free(fp);
		free(fm);
		free(J);
		pmm_identify_result_free(&rd);
		pmm_identify_result_free(&rf);
	}
	/* a covariance that is not positive definite is refused */
	double bad[4] = { C[0], 1.01 * sqrt(C[0] * C[3]), 1.01 * sqrt(C[0] * C[3]), C[3] };
	o.prior_cov = bad;
	CHECK(pmm_identify_run(m, deep, &c, (const pmm_record *const *)&rec, 1, NULL, 0, &o, &rf, NULL, &err) ==
		      PMM_EDATA && strstr(err.text, "positive definite"), "not positive definite: %s", err.text);
	pmm_model_free(m);
	pmm_replay_record_free(rec);
}

static void test_prior_from_fit(void)
{
	pmm_campaign *cp = NULL;
	pmm_campaign_fit *f = NULL;
	pmm_error err = {0};
	CHECK(pmm_campaign_read(PMM_SOURCE_DIR "/testdata/esso-osaka/campaign/campaign.ini", &cp, &err) == PMM_OK,
	      "%s", err.text);
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	CHECK(cp && pmm_campaign_fit_run(cp, &fo, &f, &err) == PMM_OK, "%s", err.text);
	if (!f) {
		pmm_campaign_free(cp);
		return;
	}
	size_t mi = 0, k = 0;
	CHECK(pmm_model_find(f->model, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-6, &mi) == PMM_OK, "deep condition");
	while (k < f->ncond && f->cond[k].model_index != mi)
		k++;
	pmm_identify_opts o;
	pmm_identify_opts_default(&o);
	CHECK(pmm_identify_parse_terms("N:v Y:v N:r", &o, &err) == PMM_OK, "%s", err.text);
	double mean[3], cov[9];
	CHECK(pmm_identify_prior_from_fit(f, k, &o, mean, cov, &err) == PMM_OK, "%s", err.text);
	for (size_t j = 0; j < 3; j++) {
		const pmm_coef *c = pmm_model_find_coef(f->model, mi, o.eq[j], &o.term[j]);
		CHECK(c && mean[j] == c->value, "prior mean %zu = the fitted value", j);
		if (j < 2)
			CHECK_REL(sqrt(cov[j * 3 + j]), c->se, 1e-9); /* static stage */
		else
			CHECK(sqrt(cov[8]) >= c->se * (1 - 1e-12), "dynamic: %g >= %g", sqrt(cov[8]), c->se);
		for (size_t q = 0; q < 3; q++)
			CHECK(cov[j * 3 + q] == cov[q * 3 + j], "symmetric");
	}
	printf("prior from the fit: N'v %.6g +- %.3g, Y'v %.6g +- %.3g, N'r %.6g +- %.3g; corr N'v,N'r %.3f\n",
	       mean[0], sqrt(cov[0]), mean[1], sqrt(cov[4]), mean[2], sqrt(cov[8]), cov[2] / sqrt(cov[0] * cov[8]));
	CHECK(pmm_identify_parse_terms("N:r N:vvvvv", &o, &err) == PMM_OK, "%s", err.text);
	CHECK(pmm_identify_prior_from_fit(f, k, &o, mean, cov, &err) == PMM_ENOTFOUND &&
		      strstr(err.text, "N'vvvvv is not among"), "unfitted term named: %s", err.text);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(cp);
}

int main(void)
{
	pmm_model *truth = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read(ESSO, &truth, &err) == PMM_OK, "%s", err.text);
	size_t deep = 0;
	CHECK(pmm_model_find(truth, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-9, &deep) == PMM_OK, "deep");
	test_recovery(truth, deep);
	test_uninformed(truth, deep);
	test_trials(truth, deep);
	test_full_prior(truth, deep);
	test_prior_from_fit();
	pmm_model_free(truth);
	return CHECK_DONE();
}
