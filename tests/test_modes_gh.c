/* Modes G (static drift and rudder) and H (rotating arm) against
 * independent references:
 *
 *  - the rotating arm's inertia: a hand-written log of constant forces with
 *    a yaw rate channel, forces_include_inertia = yes, analysed: the means
 *    gain exactly the closed-form centripetal forces of the steady turn,
 *    X_rb = -m (v r + xG r^2), Y_rb = m u r, N_rb = m xG u r, whose values
 *    at the chosen state are written here as numbers worked out by hand;
 *    the nominal yaw_rate and radius keys (r = U / radius) stand in for the
 *    channel; r' = r L / U with the mean speed;
 *  - a known model with drift-rudder and r cross terms, sailed by pmm synth
 *    through A, B, G and H grids with noise on the forces and on the
 *    logged yaw rate, analysed, and fitted back on the mode table's
 *    candidate terms of A, B, G and H: every coefficient within 4 of its
 *    standard errors of the truth, and the cross terms determined (se below
 *    10 % of the value), so that the recovery is a real one;
 *  - the fit plots: G runs drawn as their own curves, never on the A
 *    (delta = 0) curve of the drift figure or the B (beta = 0) curve of the
 *    rudder figure; the arm figure one family per (beta, delta). */
#include "check.h"
#include "synthgrid.h"
#include "tmpdir.h"

#include <pmm/pmm.h>
#include <pmm/repeats.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

static char tmp[256];

static const char *tpath(const char *name)
{
	return test_path(tmp, name);
}

static void write_text(const char *name, const char *text)
{
	CHECK(test_write_text(tpath(name), text) == 0, "writing %s", name);
}

/* ---- the steady turn's inertia, by hand ---- */

/* A campaign of one H run: U = 1 m/s, beta = 10 deg, r = 0.1 rad/s (or the
 * run's keys), mass 100 kg, xG = 0.1 m, constant forces X0 = 2, Y0 = -3,
 * N0 = 4 (N, N m). */
static void arm_campaign(const char *inertia, const char *run_keys, int rate_channel)
{
	char ini[1024];
	snprintf(ini, sizeof ini,
		 "[campaign]\nname = arm\nforces_include_inertia = %s\n"
		 "[ship]\nlpp = 2 m\nbeam = 0.3 m\ndraught = 0.1 m\nmass = 100 kg\n"
		 "radius_of_gyration = 0.5 m\nxg = 0.1 m\nrho = 1000 kg/m^3\n"
		 "[run H1]\nfile = h1.csv\nmode = H\nh_T = 10\nspeed = 1 m/s\ndrift = 10 deg\n%s",
		 inertia, run_keys);
	write_text("arm.ini", ini);
	FILE *f = fopen(tpath("h1.csv"), "w");
	if (!f)
		return;
	fprintf(f, "time,U,psi,%sdelta,X,Y,N\n", rate_channel ? "r," : "");
	for (int i = 0; i < 200; i++) {
		fprintf(f, "%.2f,1,%.17g,", i * 0.1, 10 * DEG);
		if (rate_channel)
			fprintf(f, "0.1,");
		fprintf(f, "0,2,-3,4\n");
	}
	fclose(f);
}

static int analyse_arm(pmm_run_result *res, pmm_error *e)
{
	pmm_campaign *c = NULL;
	int st = pmm_campaign_read(tpath("arm.ini"), &c, e);
	if (st == PMM_OK)
		st = pmm_analysis_run(c, &c->run[0], res, e);
	pmm_campaign_free(c);
	return st;
}

static void test_arm_inertia(void)
{
	/* q L^2 = 1/2 1000 1^2 2^2 = 2000 N; q L^3 = 4000 N m */
	const double qL2 = 2000, qL3 = 4000;
	/* by hand: u = cos 10 deg = 0.984807753012208, v = -sin 10 deg =
	 * -0.173648177666930; X_rb = -100 (v 0.1 + 0.1 0.01) = 1.73648177666930
	 * - 0.1; Y_rb = 100 u 0.1 = 9.84807753012208; N_rb = 100 0.1 u 0.1 */
	const double xrb = 1.63648177666930, yrb = 9.84807753012208, nrb = 0.984807753012208;
	pmm_run_result r;
	pmm_error e = {0};
	arm_campaign("yes", "yaw_rate = 999 deg/s\n", 1); /* the channel wins over the nominal */
	int st = analyse_arm(&r, &e);
	CHECK(st == PMM_OK, "arm run: %s", e.text);
	if (st == PMM_OK) {
		CHECK_REL(r.X.mean, (2 + xrb) / qL2, 1e-12);
		CHECK_REL(r.Y.mean, (-3 + yrb) / qL2, 1e-12);
		CHECK_REL(r.N.mean, (4 + nrb) / qL3, 1e-12);
		CHECK_REL(r.r_amp, 0.1 * 2 / 1.0, 1e-12); /* r' = r L / U */
		CHECK(r.inertia_removed == 1 && r.inertia_included == 0, "inertia removed, says so");
		pmm_state s;
		pmm_design_state(&r, 0.0, &s);
		CHECK_REL(s.r, 0.2, 1e-12);
		CHECK_REL(s.v, -0.173648177666930, 1e-12);
		CHECK(s.vd == 0 && s.rd == 0 && s.ud == 0, "no accelerations in a steady turn");
		CHECK(r.flags == 0, "flags %u", r.flags);
	}
	/* no channel: the nominal; forces as logged without inertia */
	arm_campaign("no", "yaw_rate = 5.729577951308232 deg/s\n", 0);
	st = analyse_arm(&r, &e);
	CHECK(st == PMM_OK, "arm run, nominal rate: %s", e.text);
	if (st == PMM_OK) {
		CHECK_REL(r.r_amp, 0.2, 1e-12);
		CHECK_REL(r.Y.mean, -3 / qL2, 1e-12);
		CHECK(r.inertia_removed == 0 && r.inertia_included == 0, "nothing to remove");
	}
	/* the arm's radius: r = U / radius = 1 / 10 */
	arm_campaign("yes", "radius = 10 m\n", 0);
	st = analyse_arm(&r, &e);
	CHECK(st == PMM_OK, "arm run, radius: %s", e.text);
	if (st == PMM_OK) {
		CHECK_REL(r.r_amp, 0.2, 1e-12);
		CHECK_REL(r.Y.mean, (-3 + yrb) / qL2, 1e-12);
	}
	/* bad input: an arm without a turn, a turn given twice, a turning A run */
	static const struct {
		const char *keys, *mode, *text;
	} bad[] = {
		{"", "H", "needs a nonzero yaw_rate (deg/s) or radius"},
		{"radius = 10 m\nyaw_rate = 1 deg/s\n", "H", "gives both yaw_rate and radius"},
		{"radius = 0 m\n", "H", "needs a nonzero yaw_rate"},
	};
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		arm_campaign("yes", bad[i].keys, 0);
		pmm_campaign *c = NULL;
		st = pmm_campaign_read(tpath("arm.ini"), &c, &e);
		CHECK(st == PMM_EDATA && strstr(e.text, bad[i].text), "bad arm %zu: %d %s", i, st, e.text);
		pmm_campaign_free(c);
	}
	char ini[512];
	snprintf(ini, sizeof ini,
		 "[campaign]\nname = a\n[ship]\nlpp = 2 m\nbeam = 0.3 m\ndraught = 0.1 m\nmass = 100 kg\n"
		 "[run A1]\nfile = h1.csv\nmode = A\nh_T = 10\nspeed = 1\nyaw_rate = 2 deg/s\n");
	write_text("arm.ini", ini);
	pmm_campaign *c = NULL;
	st = pmm_campaign_read(tpath("arm.ini"), &c, &e);
	CHECK(st == PMM_EDATA && strstr(e.text, "only a rotating-arm run (mode H)"), "turning A run: %s", e.text);
	pmm_campaign_free(c);
	/* repeats: arm runs at one drift and rudder angle but other radii are
	 * other test points; at one radius they repeat */
	pmm_run a = {.mode = 'H', .h_T = 10, .speed = 1, .eta = 1, .drift = 0.1, .yaw_rate = 0.1}, b = a;
	pmm_repeat_tol tol;
	pmm_repeats_tol_default(&tol);
	CHECK(pmm_repeats_match(&a, &b, &tol), "one turn: repeats");
	b.yaw_rate = 0.2;
	CHECK(!pmm_repeats_match(&a, &b, &tol), "another turn: not a repeat");
}

/* ---- a known model sailed through A, B, G, H and fitted back ---- */

static const double Lpp = 8.125, U0 = 0.5848;

struct truth {
	int eq;
	const char *term;
	double value;
};

static const struct truth model_terms[] = {
	{PMM_EQ_X, "0", -150e-5}, {PMM_EQ_X, "vv", -300e-5}, {PMM_EQ_X, "dd", -200e-5},
	{PMM_EQ_X, "vd", 150e-5}, {PMM_EQ_X, "rr", 100e-5},  {PMM_EQ_X, "vr", 1000e-5},
	{PMM_EQ_X, "rd", -100e-5},
	{PMM_EQ_Y, "0", 20e-5},     {PMM_EQ_Y, "v", -2100e-5},   {PMM_EQ_Y, "v|v|", -4000e-5},
	{PMM_EQ_Y, "d", 400e-5},    {PMM_EQ_Y, "ddd", -300e-5},  {PMM_EQ_Y, "vvd", 500e-5},
	{PMM_EQ_Y, "vdd", -200e-5}, {PMM_EQ_Y, "r", 800e-5},     {PMM_EQ_Y, "r|r|", 300e-5},
	{PMM_EQ_Y, "vrr", -1500e-5}, {PMM_EQ_Y, "vvr", -2000e-5}, {PMM_EQ_Y, "rrd", -100e-5},
	{PMM_EQ_Y, "rdd", 150e-5},  {PMM_EQ_Y, "vrd", 300e-5},
	{PMM_EQ_N, "0", -5e-5},     {PMM_EQ_N, "v", -900e-5},    {PMM_EQ_N, "v|v|", 200e-5},
	{PMM_EQ_N, "d", -200e-5},   {PMM_EQ_N, "ddd", 150e-5},   {PMM_EQ_N, "vvd", -250e-5},
	{PMM_EQ_N, "vdd", 100e-5},  {PMM_EQ_N, "r", -350e-5},    {PMM_EQ_N, "r|r|", -150e-5},
	{PMM_EQ_N, "vrr", 300e-5},  {PMM_EQ_N, "vvr", -700e-5},  {PMM_EQ_N, "rrd", 50e-5},
	{PMM_EQ_N, "rdd", -80e-5},  {PMM_EQ_N, "vrd", -150e-5},
};
#define NTRUTH (sizeof model_terms / sizeof *model_terms)

static double truth_of(int eq, const pmm_term *t)
{
	for (size_t i = 0; i < NTRUTH; i++) {
		pmm_term u;
		pmm_term_parse(model_terms[i].term, &u, NULL);
		if (model_terms[i].eq == eq && pmm_term_equal(&u, t))
			return model_terms[i].value;
	}
	return 0;
}

static pmm_model *known_model(void)
{
	pmm_model *m = pmm_model_new();
	size_t c;
	pmm_model_add_condition(m, 5.0, U0 / sqrt(9.80665 * Lpp), PMM_REGIME_AHEAD, &c);
	pmm_model_set_speed(m, c, U0, PMM_SOURCE_GIVEN, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_M, 1818e-5, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_IZ, 1818e-5 / 16, PMM_SOURCE_ASSUMED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_XG, 0, PMM_SOURCE_ASSUMED, NULL, 0);
	for (size_t i = 0; i < NTRUTH; i++)
		pmm_model_set(m, c, model_terms[i].eq, model_terms[i].term, model_terms[i].value,
			      PMM_SOURCE_GIVEN);
	return m;
}


static pmm_synth_plan *known_plan(void)
{
	pmm_synth_plan *p = malloc(sizeof *p);
	pmm_synth_plan_default(p);
	snprintf(p->name, sizeof p->name, "G and H");
	p->ship.lpp = Lpp;
	p->ship.beam = 1.325;
	p->ship.draught = 0.545;
	p->ship.mass = 4875.7;
	p->ship.kzz = 0.25 * Lpp;
	p->ship.xg = 0.2; /* so that the arm's N_rb = m xG u r is not zero */
	p->depths.n = 1;
	p->depths.v[0] = 5.0;
	p->speed = U0;
	p->static_duration = 10;
	p->noise[PMM_CH_X] = 0.3;
	p->noise[PMM_CH_Y] = 0.5;
	p->noise[PMM_CH_N] = 1.0;
	p->noise[PMM_CH_YAW_RATE] = 0.02 * DEG;
	const double drift[] = {-20 * DEG, -12 * DEG, -6 * DEG, 0, 6 * DEG, 12 * DEG, 20 * DEG};
	const double rudder[] = {-30 * DEG, -15 * DEG, 0, 15 * DEG, 30 * DEG};
	test_set_list(&test_add_grid(p, 'A')->drift, drift, 7);
	test_set_list(&test_add_grid(p, 'B')->rudder, rudder, 5);
	pmm_synth_grid *g = test_add_grid(p, 'G');
	const double gd[] = {-12 * DEG, -6 * DEG, 0, 6 * DEG, 12 * DEG}, gr[] = {-20 * DEG, -10 * DEG, 10 * DEG, 20 * DEG};
	test_set_list(&g->drift, gd, 5);
	test_set_list(&g->rudder, gr, 4);
	/* the arm: r' = r L / U of +-0.2, +-0.4 by radius R = L / r' (r = U / R) */
	g = test_add_grid(p, 'H');
	const double radius[] = {-Lpp / 0.4, -Lpp / 0.2, Lpp / 0.2, Lpp / 0.4};
	const double hd[] = {-8 * DEG, 0, 8 * DEG}, hr[] = {-20 * DEG, 0, 20 * DEG};
	g->turn_kind = PMM_SYNTH_TURN_RADIUS;
	test_set_list(&g->turn, radius, 4);
	test_set_list(&g->drift, hd, 3);
	test_set_list(&g->rudder, hr, 3);
	return p;
}

/* The mode table's candidates of the modes, without the eta terms (eta is
 * 1 throughout: they would be aliased with their parents). */
static size_t candidates(int eq, const char *modes, pmm_term *t, size_t max)
{
	size_t n = 0;
	CHECK(pmm_structure_add_modes(eq, modes, t, max, &n) == PMM_OK, "candidates of %s", modes);
	size_t k = 0;
	for (size_t j = 0; j < n; j++)
		if (t[j].e[PMM_F_N] == 0)
			t[k++] = t[j];
	return k;
}

static pmm_run_result *sail_known(size_t *nres, pmm_campaign **camp)
{
	pmm_model *m = known_model();
	pmm_synth_plan *p = known_plan();
	pmm_error e = {0};
	int st = pmm_synth_write(m, "known", p, tpath("gh"), NULL, &e);
	CHECK(st == PMM_OK, "synth: %s", e.text);
	pmm_synth_plan_free(p);
	pmm_model_free(m);
	*nres = 0;
	if (st != PMM_OK)
		return NULL;
	char ini[600];
	snprintf(ini, sizeof ini, "%s/campaign.ini", tpath("gh"));
	st = pmm_campaign_read(ini, camp, &e);
	CHECK(st == PMM_OK, "reading %s: %s", ini, e.text);
	if (st != PMM_OK)
		return NULL;
	pmm_run_result *res = calloc((*camp)->nrun, sizeof *res);
	for (size_t i = 0; i < (*camp)->nrun; i++) {
		st = pmm_analysis_run(*camp, &(*camp)->run[i], &res[i], &e);
		CHECK(st == PMM_OK && res[i].flags == 0, "run %s: %s (flags %u)", (*camp)->run[i].id, e.text,
		      res[i].flags);
	}
	*nres = (*camp)->nrun;
	return res;
}

static void test_fit_back(const pmm_run_result *res, size_t nres)
{
	size_t counts[PMM_MODE_COUNT] = {0};
	for (size_t i = 0; i < nres; i++)
		counts[pmm_mode_index(res[i].mode)]++;
	CHECK(counts[pmm_mode_index('G')] == 20 && counts[pmm_mode_index('H')] == 36, "G %zu, H %zu runs",
	      counts[pmm_mode_index('G')], counts[pmm_mode_index('H')]);
	for (int eq = PMM_EQ_X; eq <= PMM_EQ_N; eq++) {
		pmm_term t[64];
		size_t p = candidates(eq, "ABGH", t, 64);
		pmm_design *d = pmm_design_new(eq, t, p);
		pmm_rows_opts o;
		pmm_design_rows_default(&o);
		pmm_error e = {0};
		size_t nr = 0;
		int st = pmm_design_add_runs(d, NULL, res, nres, 5.0, res[0].Fn, &o, &nr, NULL, &e);
		CHECK(st == PMM_OK && nr == nres, "rows: %s (%zu of %zu runs)", e.text, nr, nres);
		pmm_regress_input in = {.n = d->n, .p = d->p, .X = d->X, .y = d->y,
					.names = (const char *const *)d->name, .has_intercept = 1,
					.intercept_col = (size_t)pmm_design_intercept(d)};
		pmm_regress_result *fit = NULL;
		st = pmm_regress_dense(&in, &fit, &e);
		CHECK(st == PMM_OK, "equation %c: %s", "XYN"[eq], e.text);
		for (size_t j = 0; st == PMM_OK && j < p; j++) {
			const double want = truth_of(eq, &t[j]), got = fit->coef[j].value, se = fit->coef[j].se;
			CHECK(fabs(got - want) <= 4 * se + 1e-9, "%c'%s: %.6g e-5, truth %.6g e-5, se %.3g e-5",
			      "XYN"[eq], d->name[j], got * 1e5, want * 1e5, se * 1e5);
			/* the cross terms and r terms are determined, not merely consistent */
			const int cross = (t[j].e[PMM_F_V] && t[j].e[PMM_F_D]) || t[j].e[PMM_F_R] || t[j].e[PMM_F_AR];
			if (cross && want != 0)
				CHECK(se < 0.1 * fabs(want), "%c'%s: se %.3g e-5 for %.4g e-5", "XYN"[eq], d->name[j],
				      se * 1e5, want * 1e5);
		}
		pmm_regress_result_free(fit);
		pmm_design_free(d);
	}
}

/* ---- the plot families ---- */

static void test_plot_families(const pmm_campaign *c, const pmm_run_result *res, size_t nres)
{
	/* the harmonics CSV through the library's own writer is the CLI's; write
	 * the columns pmm plot fit reads, from the results, as pmm harmonics does */
	FILE *f = fopen(tpath("h.csv"), "w");
	if (!f)
		return;
	fprintf(f, "run,mode,h_T,Fn,omega' [-],beta [deg],delta [deg],eta,r'a,X'0,Y'0,N'0,inertia,flags\n");
	for (size_t i = 0; i < nres; i++)
		fprintf(f, "%s,%c,%.17g,%.17g,,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,ok\n", res[i].id,
			res[i].mode, res[i].h_T, res[i].Fn, res[i].beta / DEG, res[i].delta / DEG, res[i].eta,
			res[i].r_amp, res[i].X.mean, res[i].Y.mean, res[i].N.mean,
			res[i].inertia_removed ? "removed" : "none");
	fclose(f);
	(void)c;
	pmm_model *m = known_model();
	static const struct {
		int kind;
		size_t runs, groups;
	} want[] = {
		/* A (one curve) and G: one curve per rudder angle, 4 */
		{PMM_PLOT_FIT_DRIFT, 7 + 20, 1 + 4},
		/* B (one curve) and G: one curve per drift angle, 5; the G runs at
		 * beta = 0 make a curve of their own, not the B curve's */
		{PMM_PLOT_FIT_RUDDER, 5 + 20, 1 + 5},
		/* H: one curve per (beta, delta), 3 x 3 */
		{PMM_PLOT_FIT_ARM, 36, 9},
	};
	for (size_t k = 0; k < sizeof want / sizeof *want; k++) {
		pmm_plot_fit_opts o;
		pmm_plot_fit_opts_default(&o, want[k].kind);
		pmm_plot *p = NULL;
		pmm_plot_fit_info info;
		pmm_error e = {0};
		int st = pmm_plot_fit(tpath("h.csv"), m, &o, &p, &info, &e);
		CHECK(st == PMM_OK, "plot %s: %s", pmm_plot_fit_kind_name(want[k].kind), e.text);
		CHECK(info.runs_used == want[k].runs && info.series_groups == want[k].groups,
		      "plot %s: %zu runs in %zu families, want %zu in %zu", pmm_plot_fit_kind_name(want[k].kind),
		      info.runs_used, info.series_groups, want[k].runs, want[k].groups);
		/* the residuals of the model's own data are the noise: small */
		pmm_plot_free(p);
	}
	pmm_model_free(m);
}

int main(void)
{
	if (test_tmpdir_make(tmp, sizeof tmp, "modes-gh"))
		return 1;
	test_arm_inertia();
	size_t nres = 0;
	pmm_campaign *c = NULL;
	pmm_run_result *res = sail_known(&nres, &c);
	if (res) {
		test_fit_back(res, nres);
		test_plot_families(c, res, nres);
	}
	free(res);
	pmm_campaign_free(c);
	test_tmpdir_done(tmp);
	return CHECK_DONE();
}
