/* Does the stated uncertainty cover the truth? A small PMM campaign (static
 * drift A, pure sway C, pure yaw D) is simulated on a linear model whose
 * derivatives are known, with sensor noise drawn afresh for every repeat.
 * Its stated inputs carry errors drawn from the distributions the
 * [uncertainty] section states: the speed, Y and N channels and the sway
 * channel read with calibration errors (channel factors), the model's mass
 * stated wrong, the water temperature measured wrong (so rho from the
 * ITTC table is wrong). The campaign is fitted and its uncertainty computed;
 * the k = 2 intervals of the eight linear derivatives Y'v, Y'v., Y'r, Y'r.,
 * N'v, N'v., N'r, N'r. must cover the truth in 92-98 % of 200 repeats (ISO
 * GUM 6.2: k = 2 gives about 95 %), each derivative in at least 88 %. One
 * repeat also runs the Monte Carlo: its standard deviations agree with the
 * linear method's u. */
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/mc.h>
#include <pmm/synth.h>
#include <pmm/uncertainty.h>

#include "check.h"
#include "synthgrid.h"
#include "tmpdir.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180)
/* The sanitizer builds (tests/CMakeLists.txt) run a few repeats: the same
 * code paths for their memory and race checks, at a tenth of the time that
 * 200 repeats take under ASan and TSan; the coverage statistic itself, which
 * needs the 200, is checked by the normal build. */
#ifdef PMM_COVERAGE_REPEATS
#define REPEATS PMM_COVERAGE_REPEATS
#else
#define REPEATS 200
#endif
#define FULL_COVERAGE (REPEATS >= 200)
#define U0 0.5848
#define T_WATER 15.0

static const char *const lin_terms[4] = {"v", "v.", "r", "r."};
static const double truth[2][4] = {{-2000e-5, -1700e-5, 800e-5, -90e-5}, {-900e-5, -30e-5, -340e-5, -90e-5}};

static pmm_model *linear_model(void)
{
	pmm_model *m = pmm_model_new();
	size_t c;
	pmm_model_add_condition(m, 11.9, 0.0655, PMM_REGIME_AHEAD, &c);
	pmm_model_set_speed(m, c, U0, PMM_SOURCE_GIVEN, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_M, 1818e-5, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_IZ, 1818e-5 / 16, PMM_SOURCE_ASSUMED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_XG, 0, PMM_SOURCE_ASSUMED, NULL, 0);
	for (int i = 0; i < 4; i++) {
		pmm_model_set(m, c, PMM_EQ_Y, lin_terms[i], truth[0][i], PMM_SOURCE_GIVEN);
		pmm_model_set(m, c, PMM_EQ_N, lin_terms[i], truth[1][i], PMM_SOURCE_GIVEN);
	}
	pmm_model_set(m, c, PMM_EQ_X, "0", -1e-3, PMM_SOURCE_GIVEN);
	return m;
}

static void plan(pmm_synth_plan *p, uint64_t seed)
{
	pmm_synth_plan_default(p);
	snprintf(p->name, sizeof p->name, "coverage");
	p->ship = (pmm_ship){.lpp = 8.125, .beam = 1.325, .draught = 0.545, .mass = 4875.7, .kzz = 2.03125,
			     .scale = 40};
	pmm_unc_water_density(T_WATER, 0, &p->ship.rho, NULL);
	p->all_depths = 1;
	p->speed = U0;
	p->rate = 4;
	p->static_duration = 10;
	p->frequency = 0.3768;
	p->periods = 3;
	p->transient_periods = 1;
	p->include_inertia = 1;
	p->seed = seed;
	p->noise[PMM_CH_X] = 0.2;
	p->noise[PMM_CH_Y] = 0.2;
	p->noise[PMM_CH_N] = 1.0;
	p->noise[PMM_CH_SWAY] = 1e-4;
	p->noise[PMM_CH_YAW] = 0.01 * DEG;
	p->noise[PMM_CH_SPEED] = 5e-4;
	const double drift[5] = {-12 * DEG, -6 * DEG, 0, 6 * DEG, 12 * DEG};
	const double amp[2] = {0.15, 0.3};
	pmm_synth_grid *g = &p->grid[p->ngrid++];
	g->mode = 'A';
	test_set_list(&g->drift, drift, 5);
	g = &p->grid[p->ngrid++];
	g->mode = 'C';
	test_set_list(&g->sway, amp, 2);
	g->sway_kind = PMM_SYNTH_AMP_DIM;
	g = &p->grid[p->ngrid++];
	g->mode = 'D';
	test_set_list(&g->sway, amp, 2);
	g->sway_kind = PMM_SYNTH_AMP_DIM;
}

/* A channel read through a calibration factor. */
static void calibrate(pmm_campaign *c, int id, const char *column, double factor)
{
	pmm_channel *ch = &c->channel[id];
	ch->mapped = 1;
	snprintf(ch->column, sizeof ch->column, "%s", column);
	ch->factor = factor;
}

static double draw(pmm_mc_rng *r, const pmm_unc_input *in)
{
	return in->dist == PMM_UNC_RECTANGULAR ? in->u * sqrt(3.0) * (2 * pmm_mc_rng_uniform(r) - 1)
					       : in->u * pmm_mc_rng_normal(r);
}

static void stated(pmm_unc_spec *sp)
{
	pmm_unc_spec_default(sp);
	sp->present = 1;
	const struct {
		int id;
		double u;
		int basis, dist;
	} in[] = {
		{PMM_UNC_SPEED, 0.003, PMM_UNC_OF_READING, PMM_UNC_NORMAL},
		{PMM_UNC_Y, 0.005, PMM_UNC_OF_READING, PMM_UNC_NORMAL},
		{PMM_UNC_N, 0.005, PMM_UNC_OF_READING, PMM_UNC_RECTANGULAR},
		{PMM_UNC_SWAY_AMP, 0.01, PMM_UNC_OF_READING, PMM_UNC_NORMAL},
		{PMM_UNC_MASS, 0.01, PMM_UNC_OF_READING, PMM_UNC_NORMAL},
		{PMM_UNC_TEMPERATURE, 0.5, PMM_UNC_ABSOLUTE, PMM_UNC_NORMAL},
	};
	for (size_t i = 0; i < sizeof in / sizeof in[0]; i++)
		sp->in[in[i].id] = (pmm_unc_input){.set = 1, .u = in[i].u, .basis = in[i].basis, .dist = in[i].dist};
}

/* Repeat runs: every test point run twice. The precision comes from the
 * repeats: the run table's precision of a static run's Y' is the pooled SD
 * of the repeat pairs, computed here from the runs' means; the static
 * derivatives' precision is of the size of the fit's SE (both see the same
 * sensor noise). */
static void test_repeats(const pmm_model *m, pmm_synth_plan *p, const pmm_campaign_fit_opts *fo, const char *tmp)
{
	plan(p, 77);
	const double drift[6] = {-12 * DEG, -12 * DEG, 0, 0, 12 * DEG, 12 * DEG};
	const double amp[2] = {0.2, 0.2};
	test_set_list(&p->grid[0].drift, drift, 6);
	test_set_list(&p->grid[1].sway, amp, 2);
	test_set_list(&p->grid[2].sway, amp, 2);
	char dir[600], ini[700];
	snprintf(dir, sizeof dir, "%s/rep", tmp);
	snprintf(ini, sizeof ini, "%s/campaign.ini", dir);
	pmm_error e = {0};
	pmm_campaign *c = NULL;
	CHECK(pmm_synth_write(m, "linear", p, dir, NULL, &e) == PMM_OK, "%s", e.text);
	CHECK(pmm_campaign_read(ini, &c, &e) == PMM_OK, "%s", e.text);
	if (!c)
		return;
	pmm_unc_spec sp;
	pmm_unc_spec_default(&sp);
	pmm_unc_opts o;
	pmm_unc_opts_default(&o);
	o.ndraws = 0;
	pmm_unc_result *r = NULL;
	CHECK(pmm_uncertainty_run(c, &sp, fo, &o, &r, &e) == PMM_OK, "%s", e.text);
	if (r) {
		CHECK(r->precision_method == PMM_UNC_PREC_REPEATS && r->nrepeat_groups == 5, "%zu repeat groups",
		      r->nrepeat_groups);
		double ss = 0;
		int dof = 0;
		for (size_t i = 0; i + 1 < c->nrun; i++)
			if (c->run[i].mode == 'A' && c->run[i + 1].mode == 'A' && c->run[i].drift == c->run[i + 1].drift) {
				double d = r->fit->run[i].Y.mean - r->fit->run[i + 1].Y.mean;
				ss += d * d / 2;
				dof++;
				i++;
			}
		CHECK(dof == 3, "%d pairs", dof);
		for (size_t i = 0; i < r->nrun; i++)
			if (c->run[r->run[i].run].mode == 'A')
				CHECK_REL(r->run[i].precision[3], sqrt(ss / dof), 1e-12);
		for (size_t i = 0; i < r->ncoef; i++)
			if (!strcmp(r->coef[i].stage, "static") && r->coef[i].eq != PMM_EQ_X)
				CHECK(r->coef[i].precision > 0.2 * r->coef[i].fit_se && r->coef[i].precision < 5 * r->coef[i].fit_se,
				      "precision %g against the fit's SE %g", r->coef[i].precision, r->coef[i].fit_se);
	}
	pmm_unc_result_free(r);
	/* repeats = no: the regression's */
	sp.repeats = 0;
	CHECK(pmm_uncertainty_run(c, &sp, fo, &o, &r, &e) == PMM_OK, "%s", e.text);
	if (r) {
		CHECK(r->precision_method == PMM_UNC_PREC_REGRESSION, "repeats = no");
		for (size_t i = 0; i < r->ncoef; i++)
			if (!strcmp(r->coef[i].stage, "static"))
				CHECK_REL(r->coef[i].precision, r->coef[i].fit_se, 1e-9);
	}
	pmm_unc_result_free(r);
	pmm_campaign_free(c);
}

int main(void)
{
	char tmp[512];
	if (test_tmpdir_make(tmp, sizeof tmp, "coverage"))
		return 1;
	pmm_model *m = linear_model();
	pmm_synth_plan *p = calloc(1, sizeof *p);
	pmm_unc_spec sp;
	stated(&sp);
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.sel.method = PMM_SELECT_NONE;
	pmm_term tx[1], ty[4];
	pmm_term_parse("0", &tx[0], NULL);
	for (int i = 0; i < 4; i++)
		pmm_term_parse(lin_terms[i], &ty[i], NULL);
	fo.terms[PMM_EQ_X] = tx;
	fo.nterms[PMM_EQ_X] = 1;
	fo.terms[PMM_EQ_Y] = fo.terms[PMM_EQ_N] = ty;
	fo.nterms[PMM_EQ_Y] = fo.nterms[PMM_EQ_N] = 4;
	int covered[2][4] = {{0}}, n = 0;
	double mc_worst = 0;
	pmm_mc_rng rng;
	pmm_mc_rng_init(&rng, 20261221, 0);
	for (int rep = 0; rep < REPEATS; rep++) {
		char dir[600], ini[700];
		snprintf(dir, sizeof dir, "%s/r", tmp);
		snprintf(ini, sizeof ini, "%s/campaign.ini", dir);
		plan(p, 1000 + (uint64_t)rep);
		pmm_error e = {0};
		int st = pmm_synth_write(m, "linear", p, dir, NULL, &e);
		CHECK(st == PMM_OK, "synth: %s", e.text);
		pmm_campaign *c = NULL;
		if (st == PMM_OK && (st = pmm_campaign_read(ini, &c, &e)) != PMM_OK)
			CHECK(0, "%s", e.text);
		if (st != PMM_OK)
			break;
		/* the errors of this repeat's inputs: what was logged and stated */
		calibrate(c, PMM_CH_SPEED, "U", 1 + draw(&rng, &sp.in[PMM_UNC_SPEED]));
		calibrate(c, PMM_CH_Y, "Y", 1 + draw(&rng, &sp.in[PMM_UNC_Y]));
		calibrate(c, PMM_CH_N, "N", 1 + draw(&rng, &sp.in[PMM_UNC_N]));
		calibrate(c, PMM_CH_SWAY, "y", 1 + draw(&rng, &sp.in[PMM_UNC_SWAY_AMP]));
		c->ship.mass *= 1 + draw(&rng, &sp.in[PMM_UNC_MASS]);
		sp.temperature = T_WATER + draw(&rng, &sp.in[PMM_UNC_TEMPERATURE]);
		pmm_unc_water_density(sp.temperature, 0, &c->ship.rho, NULL);

		pmm_unc_opts o;
		pmm_unc_opts_default(&o);
		o.ndraws = rep == 0 ? 200 : 0;
		pmm_unc_result *r = NULL;
		st = pmm_uncertainty_run(c, &sp, &fo, &o, &r, &e);
		CHECK(st == PMM_OK, "repeat %d: %s", rep, e.text);
		if (st == PMM_OK) {
			int found = 0;
			for (size_t i = 0; i < r->ncoef; i++) {
				const pmm_unc_coef *u = &r->coef[i];
				char t[32];
				pmm_term_string(&u->term, t, sizeof t);
				for (int k = 0; k < 4; k++)
					if (u->eq != PMM_EQ_X && !strcmp(t, lin_terms[k])) {
						double b = truth[u->eq - 1][k];
						covered[u->eq - 1][k] += fabs(u->value - b) <= 2 * u->u;
						found++;
						if (rep == 0)
							mc_worst = fmax(mc_worst, fabs(u->mc.sd / u->u - 1));
					}
			}
			CHECK(found == 8, "repeat %d: %d linear derivatives", rep, found);
			n++;
		}
		pmm_unc_result_free(r);
		pmm_campaign_free(c);
		if (st != PMM_OK)
			break;
	}
	int total = 0;
	for (int q = 0; q < 2; q++)
		for (int k = 0; k < 4; k++) {
			printf("%c'%s covered in %d of %d repeats\n", "YN"[q], lin_terms[k], covered[q][k], n);
			if (FULL_COVERAGE)
				CHECK(covered[q][k] >= 0.88 * n, "%c'%s: %d of %d", "YN"[q], lin_terms[k],
				      covered[q][k], n);
			total += covered[q][k];
		}
	test_repeats(m, p, &fo, tmp);
	double share = 100.0 * total / (8.0 * n);
	printf("all: %.1f %% of %d intervals; Monte Carlo SD / linear u - 1: at most %.3f\n", share, 8 * n, mc_worst);
	CHECK(n == REPEATS, "%d of %d repeats completed", n, REPEATS);
	if (FULL_COVERAGE)
		CHECK(share >= 92 && share <= 98, "coverage %.1f %% of %d repeats", share, n);
	else
		printf("sanitizer build: %d repeats, coverage not judged (the normal build checks it on 200)\n",
		       REPEATS);
	/* 200 draws: the SD is within about 5 % of its own; linear and MC agree */
	CHECK(mc_worst < 0.15, "Monte Carlo against linear: %.3f", mc_worst);
	free(p);
	pmm_model_free(m);
	test_tmpdir_done(tmp);
	return CHECK_DONE();
}
