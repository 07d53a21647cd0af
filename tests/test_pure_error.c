/* Repeat runs as the precision estimate (pmm/pureerror.h, docs/statistics.md
 * "Repeat runs"), against a hand computation on a small static-drift
 * campaign given as a steady-force table.
 *
 * Y' = Y'v v' is fitted through the origin on runs at five drift angles,
 * two of them repeated (three runs at 4 deg, two at 8 deg, recognised by
 * their set values). By hand, from the design's own regressors x_i and
 * responses y_i: b = sum x y / sum x^2, s^2 = RSS / (n - 1), and the pure
 * error s_pe^2 = sum over the points of sum (y - ybar)^2 / sum (m - 1) on
 * 3 dof. Case 1: the repeats scatter more than the single runs stray from
 * the line, s_pe^2 > s^2, and SE = sqrt(s_pe^2 / sum x^2), t = b / SE,
 * tT = t_{0.025}(3), F = (sum y^2 - RSS) / s_pe^2 against F_{0.05}(1, 3).
 * Case 2: the data follow v + v|v| (the fitted v alone lacks fit) and the
 * repeats agree closely: s^2 > s_pe^2 and the regression's estimate stays,
 * bit for bit. The same holds in the campaign fit and its model file. */
#include <pmm/pmm.h>

#include "check.h"
#include "tmpdir.h"

#include <gsl/gsl_cdf.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NRUN 8

static char dir[512];

/* drift (deg), and a deviation of Y (N) added to the model's force */
static const double drift[NRUN] = {2, 4, 4, 4, 6, 8, 8, 10};
static const int point[NRUN] = {-1, 1, 1, 1, -1, 2, 2, -1}; /* the repeat groups by construction */

static pmm_campaign *write_campaign(const char *name, const double *dev, double yvv)
{
	const double U = 0.625, q = 0.5 * 1000 * U * U, L = 8.125;
	char path[1024];
	snprintf(path, sizeof path, "%s/%s.csv", dir, name);
	FILE *f = fopen(path, "w");
	if (!f)
		return NULL;
	fprintf(f, "id,mode,h_T,speed [m/s],drift [deg],X [N],Y [N],N [N*m]\n");
	for (int i = 0; i < NRUN; i++) {
		double v = -sin(drift[i] * M_PI / 180);
		double Y = q * L * L * (-0.024 * v + yvv * v * fabs(v)) + dev[i];
		fprintf(f, "R%d,A,11.9,%.17g,%.17g,%.17g,%.17g,%.17g\n", i, U, drift[i], -10.0 + 0.1 * i, Y, 2.5 * Y);
	}
	fclose(f);
	snprintf(path, sizeof path, "%s/%s.ini", dir, name);
	f = fopen(path, "w");
	if (!f)
		return NULL;
	fprintf(f, "[campaign]\nruns = %s.csv\n[ship]\nlpp = 8.125\nbeam = 1.325\ndraught = 0.545\nmass = 4875.7\n",
		name);
	fclose(f);
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	CHECK(pmm_campaign_read(path, &c, &e) == PMM_OK, "%s: %s", name, e.text);
	return c;
}

struct hand {
	double b, sxx, rss, s2, pe_ss, pe_dof, tss;
};

static struct hand by_hand(const pmm_design *d)
{
	struct hand h = {0};
	double sxy = 0;
	for (size_t i = 0; i < d->n; i++) {
		h.sxx += d->X[i] * d->X[i];
		sxy += d->X[i] * d->y[i];
		h.tss += d->y[i] * d->y[i];
	}
	h.b = sxy / h.sxx;
	for (size_t i = 0; i < d->n; i++)
		h.rss += (d->y[i] - h.b * d->X[i]) * (d->y[i] - h.b * d->X[i]);
	h.s2 = h.rss / (double)(d->n - 1);
	for (int g = 1; g <= 2; g++) {
		double m = 0, cnt = 0;
		for (size_t i = 0; i < d->n; i++)
			if (point[d->row[i].run] == g) {
				m += d->y[i];
				cnt++;
			}
		m /= cnt;
		for (size_t i = 0; i < d->n; i++)
			if (point[d->row[i].run] == g)
				h.pe_ss += (d->y[i] - m) * (d->y[i] - m);
		h.pe_dof += cnt - 1;
	}
	return h;
}

/* Analyses c, fits Y on v and applies the rule; returns the hand values. */
static void one_case(pmm_campaign *c, int expect_used)
{
	pmm_run_result res[NRUN];
	pmm_error e = {0};
	pmm_run_batch b = {.nthreads = 1, .res = res};
	CHECK(pmm_analysis_runs(c, &b, &e) == PMM_OK, "analysis: %s", e.text);
	size_t label[NRUN];
	CHECK(pmm_repeat_labels(c, res, NRUN, NULL, label) == 2, "two repeated points");
	for (int i = 0; i < NRUN; i++)
		for (int j = 0; j < NRUN; j++)
			CHECK((point[i] >= 0 && point[i] == point[j]) == (label[i] != (size_t)-1 && label[i] == label[j]),
			      "labels of runs %d, %d", i, j);
	pmm_term v;
	pmm_term_parse("v", &v, NULL);
	pmm_design *d = pmm_design_new(PMM_EQ_Y, &v, 1);
	pmm_rows_opts ro;
	pmm_design_rows_default(&ro);
	double ht, fn;
	pmm_condition_of_run(&res[0], &ht, &fn);
	CHECK(pmm_design_add_runs(d, c, res, NRUN, ht, fn, &ro, NULL, NULL, &e) == PMM_OK && d->n == NRUN, "rows");
	struct hand h = by_hand(d);
	pmm_regress_input in = {.n = d->n, .p = 1, .X = d->X, .y = d->y, .alpha = 0.05};
	pmm_regress_result *fit = NULL, *plain = NULL;
	CHECK(pmm_regress_dense(&in, &fit, &e) == PMM_OK && pmm_regress_dense(&in, &plain, &e) == PMM_OK, "fit");
	pmm_pure_error pe;
	CHECK(pmm_pure_error_rows(d, label, &pe) == PMM_OK, "pure error");
	CHECK(pe.dof == 3 && pe.npoint == 2, "dof %g, points %zu", pe.dof, pe.npoint);
	CHECK_REL(pe.ss, h.pe_ss, 1e-12);
	CHECK_REL(pe.var, h.pe_ss / 3, 1e-12);
	int used = pmm_pure_error_apply(fit, &pe);
	CHECK(used == expect_used && pe.used == expect_used, "used %d, expected %d (pe %.4g, s^2 %.4g)", used,
	      expect_used, pe.var, h.s2);
	CHECK_REL(pe.resid_var, h.s2, 1e-10);
	CHECK(pe.resid_dof == NRUN - 1, "residual dof %g", pe.resid_dof);
	CHECK_REL(fit->coef[0].value, h.b, 1e-12);
	if (expect_used) {
		CHECK(pe.var > h.s2, "case 1 has the larger pure error");
		const double se = sqrt(h.pe_ss / 3 / h.sxx);
		CHECK_REL(fit->coef[0].se, se, 1e-10);
		CHECK_REL(fit->coef[0].t, h.b / se, 1e-10);
		CHECK_REL(fit->t_crit, gsl_cdf_tdist_Qinv(0.025, 3), 1e-12);
		CHECK_REL(fit->coef[0].p_value, 2 * gsl_cdf_tdist_Q(fabs(h.b / se), 3), 1e-8);
		CHECK_REL(fit->coef[0].ci_low, h.b - gsl_cdf_tdist_Qinv(0.025, 3) * se, 1e-10);
		CHECK_REL(fit->f, (h.tss - h.rss) / (h.pe_ss / 3), 1e-9);
		CHECK_REL(fit->f_crit, gsl_cdf_fdist_Qinv(0.05, 1, 3), 1e-12);
		CHECK(fit->f_df2 == 3, "F on %g dof", fit->f_df2);
		CHECK(fit->s == plain->s && fit->rss == plain->rss, "s and RSS are the regression's");
	} else {
		CHECK(h.s2 > pe.var, "case 2 has the larger residual mean square");
		CHECK(fit->coef[0].se == plain->coef[0].se && fit->coef[0].t == plain->coef[0].t &&
			      fit->t_crit == plain->t_crit && fit->f == plain->f && fit->f_crit == plain->f_crit,
		      "the regression's estimate is kept bit for bit");
		CHECK_REL(fit->coef[0].se, sqrt(h.s2 / h.sxx), 1e-10);
		CHECK_REL(fit->t_crit, gsl_cdf_tdist_Qinv(0.025, NRUN - 1), 1e-12);
	}
	pmm_regress_result_free(fit);
	pmm_regress_result_free(plain);

	/* the campaign fit: the static stage of Y, and the model file's SE */
	pmm_campaign_fit_opts o;
	pmm_campaign_fit_default(&o);
	o.sel.method = PMM_SELECT_NONE;
	pmm_term t0, tv;
	pmm_term_parse("0", &t0, NULL);
	pmm_term_parse("v", &tv, NULL);
	o.terms[PMM_EQ_X] = &t0;
	o.nterms[PMM_EQ_X] = 1;
	o.terms[PMM_EQ_Y] = o.terms[PMM_EQ_N] = &tv;
	o.nterms[PMM_EQ_Y] = o.nterms[PMM_EQ_N] = 1;
	pmm_campaign_fit *cf = NULL;
	CHECK(pmm_campaign_fit_run(c, &o, &cf, &e) == PMM_OK, "campaign fit: %s", e.text);
	if (cf) {
		const pmm_fit_stage *sg = &cf->cond[0].stage[PMM_EQ_Y][0];
		CHECK(sg->pe.used == expect_used && sg->pe.dof == 3, "campaign fit: used %d, dof %g", sg->pe.used,
		      sg->pe.dof);
		const pmm_coef *k = pmm_model_find_coef(cf->model, 0, PMM_EQ_Y, &tv);
		const double se = expect_used ? sqrt(h.pe_ss / 3 / h.sxx) : sqrt(h.s2 / h.sxx);
		CHECK(k && fabs(k->se - se) <= 1e-10 * se, "model file: se %.17g, by hand %.17g", k ? k->se : NAN, se);
	}
	pmm_campaign_fit_free(cf);
	pmm_design_free(d);
}

int main(void)
{
	if (test_tmpdir_make(dir, sizeof dir, "pure-error"))
		return 1;
	/* case 1: the single runs close to the line, the repeats scattered */
	const double dev1[NRUN] = {0.05, 2.0, -1.0, -1.0, -0.05, 1.5, -1.5, 0.03};
	pmm_campaign *c = write_campaign("scatter", dev1, 0);
	if (c)
		one_case(c, 1);
	pmm_campaign_free(c);
	/* case 2: a strong v|v| the fit lacks, the repeats agree to 0.01 N */
	const double dev2[NRUN] = {0, 0.01, -0.01, 0, 0, 0.01, -0.01, 0};
	c = write_campaign("lackfit", dev2, -0.03);
	if (c)
		one_case(c, 0);
	pmm_campaign_free(c);
	if (getenv("PMM_KEEP_TMP"))
		printf("scratch folder kept: %s\n", dir);
	else
		test_tmpdir_remove(dir);
	return CHECK_DONE();
}
