/* pmm synth against its own truth: the mechanism's kinematics against their
 * definitions (pmm/kinematics.h, the tangent-heading yaw of Fig. 2 D), then
 * whole campaigns sailed on known models and read back by pmm harmonics:
 *
 *  - a purely linear model, no noise, exact numbers: the quick look's Y'v,
 *    Y'v., N'v, N'v., Y'r, Y'r., N'r, N'r. come back to 1e-11 when the
 *    analysis fits K = 8 harmonics (rounding in the fits is all that is
 *    left), and to 5e-8 with the default K = 3 (the tangent heading
 *    psi = atan(y0'/U) has harmonics 5, 7 ... that bias the frequency
 *    estimate and, through it, the phase of the small in-phase terms);
 *  - the full Esso Osaka model (Tables 3-5, exchanged reading) at small
 *    amplitudes: the damping values differ from Y'v + Y'veta eta by the
 *    describing function of the v|v| and r|r| terms, (8/3pi) Y'v|v| v'a, which
 *    bounds the tolerance, and match that prediction to 1e-6;
 *  - with Gaussian noise of sd sigma on Y and N: within 4 standard errors,
 *    the standard error of a harmonic component being
 *    sigma sqrt(2/n) / (1/2 rho U^2 L^2) (L^3 for N), which the analysis's
 *    own se must reproduce;
 *  - the same seed gives the same bytes, another seed other bytes; bad
 *    plans fail with their line. */
#include "check.h"
#include "synthgrid.h"
#include "tmpdir.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/model.h>
#include <pmm/synth.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)

/* the Esso Osaka model at 1:40 and the paper's V1 */
static const double L = 8.125, RHO = 1000, U = 0.5848, W = 0.3768;
/* 2 pi / 16 s: 160 samples per period at 10 Hz */
static const double W16 = 2 * M_PI / 16;
/* chosen "true" linear derivatives (deep-water values of Tables 4-5) */
static const double YV = -2090e-5, YVD = -1694e-5, NV = -910e-5, NVD = -28.2e-5;
static const double YR = 816.4e-5, YRD = -87.9e-5, NR = -338.5e-5, NRD = -90.6e-5;

static char tmp[256];

/* ---- helpers ---- */

static const char *tpath(const char *name)
{
	return test_path(tmp, name);
}

static void write_text(const char *name, const char *text)
{
	test_write_text(tpath(name), text);
}

static void esso_ship(pmm_synth_plan *p)
{
	p->ship.lpp = L;
	p->ship.beam = 1.325;
	p->ship.draught = 0.545;
	p->ship.mass = 4875.7;
	p->ship.kzz = 0.25 * L;
	p->ship.rho = RHO;
	p->ship.scale = 40;
}

static pmm_synth_plan *new_plan(double h, double omega)
{
	pmm_synth_plan *p = malloc(sizeof *p);
	pmm_synth_plan_default(p);
	snprintf(p->name, sizeof p->name, "test");
	esso_ship(p);
	p->depths.n = 1;
	p->depths.v[0] = h;
	p->speed = U;
	p->frequency = omega;
	return p;
}

/* A linear model: Y' = Y'v v' + Y'v. v.' + Y'r r' + Y'r. r.', N' likewise. */
static pmm_model *linear_model(double h)
{
	pmm_model *m = pmm_model_new();
	size_t c;
	pmm_model_add_condition(m, h, 0.0655, PMM_REGIME_AHEAD, &c);
	pmm_model_set_speed(m, c, U, PMM_SOURCE_GIVEN, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_M, 1818e-5, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_IZ, 1818e-5 / 16, PMM_SOURCE_ASSUMED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_XG, 0, PMM_SOURCE_ASSUMED, NULL, 0);
	const char *t[4] = {"v", "v.", "r", "r."};
	const double y[4] = {YV, YVD, YR, YRD}, n[4] = {NV, NVD, NR, NRD};
	for (int i = 0; i < 4; i++) {
		pmm_model_set(m, c, PMM_EQ_Y, t[i], y[i], PMM_SOURCE_GIVEN);
		pmm_model_set(m, c, PMM_EQ_N, t[i], n[i], PMM_SOURCE_GIVEN);
	}
	pmm_model_set(m, c, PMM_EQ_X, "u.", -92.2e-5, PMM_SOURCE_GIVEN);
	pmm_model_set(m, c, PMM_EQ_X, "0", -1e-4, PMM_SOURCE_GIVEN);
	return m;
}

static pmm_model *esso_model(void)
{
	pmm_model *m = NULL;
	pmm_error e = {0};
	int st = pmm_model_read(PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv",
				&m, &e);
	CHECK(st == PMM_OK, "reading the Esso Osaka model: %s", e.text);
	return m;
}

/* Synthesises into tmp/name, analyses every run. Returns the number of
 * results (0 on failure); res must hold nmax. */
static size_t sail(const pmm_model *m, const pmm_synth_plan *p, const char *name,
		   pmm_run_result *res, size_t nmax)
{
	pmm_error e = {0};
	pmm_synth_summary sum;
	int st = pmm_synth_write(m, "test-model", p, tpath(name), &sum, &e);
	CHECK(st == PMM_OK, "synth %s: %s", name, e.text);
	if (st != PMM_OK)
		return 0;
	char ini[600];
	snprintf(ini, sizeof ini, "%s/campaign.ini", tpath(name));
	pmm_campaign *c = NULL;
	st = pmm_campaign_read(ini, &c, &e);
	CHECK(st == PMM_OK, "reading %s: %s", ini, e.text);
	if (st != PMM_OK)
		return 0;
	CHECK(c->nrun == sum.nruns && c->nrun <= nmax, "%zu runs", c->nrun);
	size_t n = 0;
	for (size_t i = 0; i < c->nrun && i < nmax; i++) {
		st = pmm_analysis_run(c, &c->run[i], &res[n], &e);
		CHECK(st == PMM_OK, "run %s: %s", c->run[i].id, e.text);
		if (st == PMM_OK)
			n++;
	}
	pmm_campaign_free(c);
	return n;
}

static pmm_linear quicklook(const pmm_run_result *res, size_t n)
{
	pmm_linear lin[4];
	size_t nlin = 0;
	memset(lin, 0, sizeof lin);
	CHECK(pmm_analysis_quicklook(res, n, lin, 4, &nlin) == PMM_OK && nlin == 1, "%zu conditions", nlin);
	return lin[0];
}

/* ---- kinematics ---- */

static void finite_difference_check(const pmm_synth_motion *m, double t)
{
	/* u. v. r. against central differences of u v r (h^2 error ~ 1e-9) */
	const double h = 1e-4;
	pmm_synth_mech a, b, k;
	pmm_synth_mechanism_at(m, t - h, &a);
	pmm_synth_mechanism_at(m, t + h, &b);
	pmm_synth_mechanism_at(m, t, &k);
	double s = fmax(1e-3, fabs(k.kin.vd) + fabs(k.kin.ud) + fabs(k.kin.rd));
	CHECK_NEAR(k.kin.ud, (b.kin.u - a.kin.u) / (2 * h), 1e-6 * s);
	CHECK_NEAR(k.kin.vd, (b.kin.v - a.kin.v) / (2 * h), 1e-6 * s);
	CHECK_NEAR(k.kin.rd, (b.kin.r - a.kin.r) / (2 * h), 1e-6 * s);
	CHECK_NEAR(k.kin.r, (b.psi - a.psi) / (2 * h), 1e-6 * fmax(1e-3, fabs(k.kin.r)));
}

static void test_kinematics(void)
{
	pmm_synth_mech k;
	pmm_synth_motion m = {.mode = 'A', .speed = U, .drift = 12 * DEG, .eta = 1};
	CHECK(pmm_synth_mechanism_at(&m, 3.0, &k) == PMM_OK, "static drift");
	/* kinematics.h: a static yaw angle psi gives beta = atan2(-v, u) = psi */
	CHECK_NEAR(atan2(-k.kin.v, k.kin.u), 12 * DEG, 1e-15);
	CHECK_NEAR(k.kin.u, U * cos(12 * DEG), 1e-15);
	CHECK(k.kin.r == 0 && k.y0 == 0, "no motion");

	const double ya = 0.2, T = 2 * M_PI / W;
	m = (pmm_synth_motion){.mode = 'C', .speed = U, .eta = 1, .sway_amplitude = ya, .omega = W,
			       .ramp = T};
	double t = 1.3 * T;
	pmm_synth_mechanism_at(&m, t, &k);
	CHECK_NEAR(k.y0, ya * sin(W * t), 1e-15);
	CHECK_NEAR(k.kin.v, ya * W * cos(W * t), 1e-15);   /* pure sway: v = y0' */
	CHECK_NEAR(k.kin.vd, -ya * W * W * sin(W * t), 1e-15);
	pmm_synth_mechanism_at(&m, 0.0, &k);
	CHECK(k.y0 == 0 && k.y0d == 0, "the ramp starts at rest: %g %g", k.y0, k.y0d);
	finite_difference_check(&m, 0.37 * T);  /* inside the ramp */

	/* pure yaw: heading tangent to the path, so v = 0 and psi peaks at atan(ya w/U) */
	m.mode = 'D';
	double vmax = 0, pmax = 0;
	for (double s = T; s < 2 * T; s += T / 200) {
		pmm_synth_mechanism_at(&m, s, &k);
		vmax = fmax(vmax, fabs(k.kin.v));
		pmax = fmax(pmax, fabs(k.psi));
		CHECK_NEAR(k.kin.u, sqrt(U * U + k.y0d * k.y0d), 1e-15);
	}
	CHECK(vmax < 1e-16, "v = %g in pure yaw", vmax);
	CHECK_NEAR(pmax, atan(ya * W / U), 1e-12);
	finite_difference_check(&m, 0.61 * T);
	finite_difference_check(&m, 1.21 * T);

	/* yaw with drift: the drift angle stays beta along the whole path */
	m.drift = -8 * DEG;
	for (double s = 0; s < 2 * T; s += T / 50) {
		pmm_synth_mechanism_at(&m, s, &k);
		CHECK_NEAR(atan2(-k.kin.v, k.kin.u), -8 * DEG, 1e-14);
	}

	/* combined: y0 = ya sin(wt + phase), psi = beta + psia cos(wt) */
	m = (pmm_synth_motion){.mode = 'E', .speed = U, .eta = 1, .drift = 3 * DEG, .sway_amplitude = ya,
			       .yaw_amplitude = 4 * DEG, .phase = 60 * DEG, .omega = W, .ramp = T};
	pmm_synth_mechanism_at(&m, t, &k);
	CHECK_NEAR(k.y0, ya * sin(W * t + 60 * DEG), 1e-15);
	CHECK_NEAR(k.psi, 3 * DEG + 4 * DEG * cos(W * t), 1e-15);
	finite_difference_check(&m, 0.8 * T);
	finite_difference_check(&m, 1.7 * T);

	/* surge: carriage speed U + xa w cos(wt) */
	m = (pmm_synth_motion){.mode = 'F', .speed = U, .eta = 1, .surge_amplitude = 0.1, .omega = W,
			       .ramp = T};
	pmm_synth_mechanism_at(&m, t, &k);
	CHECK_NEAR(k.U, U + 0.1 * W * cos(W * t), 1e-15);
	CHECK_NEAR(k.kin.u, k.U, 1e-15);
	finite_difference_check(&m, 0.45 * T);

	m.mode = 'Q';
	CHECK(pmm_synth_mechanism_at(&m, 0, &k) == PMM_EINVAL, "unknown mode");
	m.mode = 'C';
	m.omega = 0;
	CHECK(pmm_synth_mechanism_at(&m, 0, &k) == PMM_EINVAL, "no frequency");
}

/* ---- the linear model: exact ---- */

/* A pure-sway grid (mode C) at the n amplitudes v'a of va and a pure-yaw grid
 * (mode D) at the n r'a of ra, amplitudes in the prime system. */
static void add_sway_yaw(pmm_synth_plan *p, const double *va, const double *ra, size_t n)
{
	pmm_synth_grid *g = test_add_grid(p, 'C');
	test_set_list(&g->sway, va, n);
	g->sway_kind = PMM_SYNTH_AMP_PRIME;
	g = test_add_grid(p, 'D');
	test_set_list(&g->yaw, ra, n);
	g->yaw_kind = PMM_SYNTH_AMP_PRIME;
}

static void linear_case(double omega, int inertia, int K, double tol, const char *what)
{
	pmm_model *m = linear_model(3.0);
	pmm_synth_plan *p = new_plan(3.0, omega);
	p->include_inertia = inertia;
	if (K)
		snprintf(p->analysis, sizeof p->analysis, "harmonics = %d\n", K);
	const double va[] = {0.05, 0.1, 0.2}, ra[] = {0.1, 0.2, 0.3};
	add_sway_yaw(p, va, ra, 3);
	pmm_run_result res[8];
	size_t n = sail(m, p, what, res, 8);
	CHECK(n == 6, "%s: %zu runs analysed", what, n);
	for (size_t i = 0; i < n; i++)
		CHECK(res[i].flags == 0, "%s run %s flags %u", what, res[i].id, res[i].flags);
	pmm_linear l = quicklook(res, n);
	CHECK(l.nsway == 3 && l.nyaw == 3 && !l.inertia_included, "%s: %d %d", what, l.nsway, l.nyaw);
	CHECK_REL(l.yv, YV, tol);
	CHECK_REL(l.yvd, YVD, tol);
	CHECK_REL(l.nv, NV, tol);
	CHECK_REL(l.nvd, NVD, tol);
	CHECK_REL(l.yr, YR, tol);
	CHECK_REL(l.yrd, YRD, tol);
	CHECK_REL(l.nr, NR, tol);
	CHECK_REL(l.nrd, NRD, tol);
	printf("linear %-28s worst relative error %.2e\n", what,
	       fmax(fmax(fmax(fabs(l.yv / YV - 1), fabs(l.yvd / YVD - 1)), fmax(fabs(l.nv / NV - 1), fabs(l.nvd / NVD - 1))),
		    fmax(fmax(fabs(l.yr / YR - 1), fabs(l.yrd / YRD - 1)), fmax(fabs(l.nr / NR - 1), fabs(l.nrd / NRD - 1)))));
	pmm_synth_plan_free(p);
	pmm_model_free(m);
}

static void test_linear_exact(void)
{
	/* K = 8 harmonics hold the tangent heading's psi = atan(a cos wt) to
	 * rounding (its harmonic 9 is ~a^9/2300 ~ 1e-13 of psi here), so the
	 * frequency is found to rounding and only the rounding of the
	 * least-squares fits over ~500 samples is left: 1e-11 */
	linear_case(W, 1, 8, 1e-11, "lin-inertia-paper-omega-K8");
	linear_case(W16, 0, 8, 1e-11, "lin-noinertia-w16-K8");
	/* the default K = 3 leaves harmonics 5, 7 ... of psi (a^5/80 ~ 1e-7 of
	 * psi at r'a 0.3) in the residual: they bias the frequency estimate by
	 * ~5e-10 and, through the phase lever of the window, the small in-phase
	 * N'r. and Y'r. by ~1e-8 */
	linear_case(W, 1, 0, 5e-8, "lin-inertia-paper-omega-K3");
	linear_case(W16, 0, 0, 5e-8, "lin-noinertia-w16-K3");
}

/* ---- static runs: the model's value itself ---- */

static void test_static_exact(void)
{
	pmm_model *m = esso_model();
	if (!m)
		return;
	pmm_synth_plan *p = new_plan(1.5, W);
	pmm_synth_grid *g = test_add_grid(p, 'A');
	const double drift[] = {-16 * DEG, 8 * DEG}, eta[] = {0.5};
	test_set_list(&g->drift, drift, 2);
	test_set_list(&g->eta, eta, 1);
	g = test_add_grid(p, 'B');
	const double rud[] = {25 * DEG};
	test_set_list(&g->rudder, rud, 1);
	p->offset[PMM_CH_Y] = 0.5; /* N */
	p->prop_rate = 7.5;
	pmm_run_result res[4];
	size_t n = sail(m, p, "static", res, 4);
	CHECK(n == 3, "%zu static runs", n);
	size_t ci;
	pmm_model_find(m, 1.5, 0.0655, PMM_REGIME_AHEAD, 1e-6, &ci);
	pmm_model_compiled *c;
	pmm_model_compile(m, ci, PMM_MODEL_NO_OVERLAY, &c);
	const double qL2 = 0.5 * RHO * U * U * L * L;
	for (size_t i = 0; i < n; i++) {
		double beta = i < 2 ? drift[i] : 0, delta = i < 2 ? 0 : rud[0], e = i < 2 ? 0.5 : 1.0;
		pmm_state s = {.u = cos(beta) - 1, .v = -sin(beta), .d = delta, .n = e};
		double f[3];
		pmm_model_eval(c, &s, f);
		CHECK_REL(res[i].X.mean, f[0], 1e-12);
		CHECK_REL(res[i].Y.mean, f[1] + 0.5 / qL2, 1e-12);  /* with the zero offset */
		CHECK_REL(res[i].N.mean, f[2], 1e-12);
		CHECK_NEAR(res[i].beta, beta, 1e-15);
		CHECK_NEAR(res[i].delta, delta, 1e-15);
		CHECK_REL(res[i].prop_rate, e * 7.5 * cos(beta), 1e-13);  /* n = eta n0 u/U0 */
	}
	pmm_model_compiled_free(c);
	pmm_synth_plan_free(p);
	pmm_model_free(m);
}

/* ---- the nonlinear Esso Osaka model at small amplitudes ---- */

static double ratio3(const pmm_run_result *res, size_t n, int mode, int yaw)
{
	double s2 = 0, s3 = 0;
	for (size_t i = 0; i < n; i++)
		if (res[i].mode == mode && fabs(res[i].beta) < 1e-3) {
			double a = yaw ? res[i].r_amp : res[i].v_amp;
			s2 += a * a;
			s3 += a * a * a;
		}
	return s3 / s2;
}

static void test_esso_small(void)
{
	pmm_model *m = esso_model();
	if (!m)
		return;
	pmm_synth_plan *p = new_plan(11.9, W16);
	/* amplitudes below the analysis's default static tolerances (0.005 Lpp,
	 * 0.5 deg): noise-free logs allow tighter ones */
	snprintf(p->analysis, sizeof p->analysis,
		 "harmonics = 8\nstatic_sway_tolerance = 1 mm\nstatic_yaw_tolerance = 0.05 deg\n");
	const double va[] = {0.01, 0.02, 0.03}, ra[] = {0.02, 0.04, 0.06};
	add_sway_yaw(p, va, ra, 3);
	pmm_run_result res[8];
	size_t n = sail(m, p, "esso-small", res, 8);
	pmm_linear l = quicklook(res, n);
	size_t ci;
	pmm_model_find(m, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-6, &ci);
	double c[16];
	const char *yt[] = {"v", "vn", "v|v|", "v.", "r", "r|r|", "r."};
	for (int i = 0; i < 7; i++) {
		pmm_model_get(m, ci, PMM_EQ_Y, yt[i], &c[i]);
		pmm_model_get(m, ci, PMM_EQ_N, yt[i], &c[7 + i]);
	}
	/* eta = 1: the linear truth is Y'v + Y'veta; v|v| adds its describing
	 * function (8/3pi) Y'v|v| v'a, least-squares weighted over the runs */
	const double df = 8 / (3 * M_PI), sv = ratio3(res, n, 'C', 0), sr = ratio3(res, n, 'D', 1);
	const double yv = c[0] + c[1], nv = c[7] + c[8];
	CHECK_NEAR(l.yv, yv, fabs(c[2]) * df * 0.03 * 1.01);   /* bound: the largest v'a */
	CHECK_NEAR(l.nv, nv, fabs(c[9]) * df * 0.03 * 1.01);
	CHECK_REL(l.yv, yv + df * c[2] * sv, 1e-6);
	CHECK_REL(l.nv, nv + df * c[9] * sv, 1e-6);
	CHECK_REL(l.yvd, c[3], 1e-9);   /* added mass: linear in v. */
	CHECK_REL(l.nvd, c[10], 1e-9);
	CHECK_NEAR(l.yr, c[4], fabs(c[5]) * df * 0.06 * 1.01);
	CHECK_NEAR(l.nr, c[11], fabs(c[12]) * df * 0.06 * 1.01);
	/* r is the derivative of atan(a cos wt), not a pure sine: its r|r| share
	 * deviates from the describing function by O(psia^2) ~ 1e-4 */
	CHECK_REL(l.yr, c[4] + df * c[5] * sr, 1e-6);
	CHECK_REL(l.nr, c[11] + df * c[12] * sr, 1e-6);
	CHECK_REL(l.yrd, c[6], 1e-9);
	CHECK_REL(l.nrd, c[13], 1e-9);
	pmm_synth_plan_free(p);
	pmm_model_free(m);
}

/* ---- noise ---- */

static void test_noise(void)
{
	pmm_model *m = linear_model(3.0);
	pmm_synth_plan *p = new_plan(3.0, W);
	const double sy = 0.2, sn = 1.0;
	p->noise[PMM_CH_Y] = sy;
	p->noise[PMM_CH_N] = sn;
	p->seed = 4242;
	p->periods = 4;
	const double va[] = {0.05, 0.1, 0.15, 0.2}, ra[] = {0.1, 0.2, 0.3, 0.4};
	add_sway_yaw(p, va, ra, 4);
	test_add_grid(p, 'A');
	pmm_run_result res[12];
	size_t n = sail(m, p, "noise", res, 12);
	CHECK(n == 9, "%zu runs", n);
	const double qL2 = 0.5 * RHO * U * U * L * L, qL3 = qL2 * L;
	double s2v = 0, s2r = 0, s2vd = 0, s2rd = 0;
	size_t nw = 0;
	for (size_t i = 0; i < n; i++) {
		const pmm_run_result *r = &res[i];
		if (r->mode == 'A') {
			double se = sy / sqrt((double)r->nused) / qL2;
			CHECK_NEAR(r->Y.mean, 0, 4 * se);
			CHECK_REL(r->Y.sd, sy / qL2, 0.25);
			continue;
		}
		/* the analysis's own standard error: sigma sqrt(2/n) / (1/2 rho U^2 L^2) */
		double se_y = sy * sqrt(2.0 / r->nused) / qL2, se_n = sn * sqrt(2.0 / r->nused) / qL3;
		CHECK_REL(r->Y.se_out, se_y, 0.2);
		CHECK_REL(r->N.se_in, se_n, 0.2);
		nw = r->nused;
		if (r->mode == 'C') {
			s2v += r->v_amp * r->v_amp;
			s2vd += r->vdot_amp * r->vdot_amp;
		} else {
			s2r += r->r_amp * r->r_amp;
			s2rd += r->rdot_amp * r->rdot_amp;
		}
	}
	pmm_linear l = quicklook(res, n);
	/* a slope through the origin over runs with amplitudes a_i has the
	 * standard error se / sqrt(sum a_i^2) */
	const double ey = sy * sqrt(2.0 / nw) / qL2, en = sn * sqrt(2.0 / nw) / qL3;
	CHECK_NEAR(l.yv, YV, 4 * ey / sqrt(s2v));
	CHECK_NEAR(l.nv, NV, 4 * en / sqrt(s2v));
	CHECK_NEAR(l.yvd, YVD, 4 * ey / sqrt(s2vd));
	CHECK_NEAR(l.nvd, NVD, 4 * en / sqrt(s2vd));
	CHECK_NEAR(l.yr, YR, 4 * ey / sqrt(s2r));
	CHECK_NEAR(l.nr, NR, 4 * en / sqrt(s2r));
	CHECK_NEAR(l.yrd, YRD, 4 * ey / sqrt(s2rd));
	CHECK_NEAR(l.nrd, NRD, 4 * en / sqrt(s2rd));
	CHECK(fabs(l.yv / YV - 1) > 1e-9, "noise must show: %.17g", l.yv);
	pmm_synth_plan_free(p);
	pmm_model_free(m);
}

/* ---- reproducibility ---- */

static void test_reproducible(void)
{
	pmm_model *m = esso_model();
	if (!m)
		return;
	pmm_synth_plan *p = new_plan(1.2, W);
	p->noise[PMM_CH_X] = p->noise[PMM_CH_Y] = 0.3;
	p->noise[PMM_CH_YAW] = 0.01 * DEG;
	p->digits = 7;
	p->seed = 77;
	pmm_synth_grid *g = test_add_grid(p, 'E');
	const double va[] = {0.1}, ra[] = {0.2};
	test_set_list(&g->sway, va, 1);
	g->sway_kind = PMM_SYNTH_AMP_PRIME;
	test_set_list(&g->yaw, ra, 1);
	g->yaw_kind = PMM_SYNTH_AMP_PRIME;
	test_add_grid(p, 'A');
	pmm_error e = {0};
	CHECK(pmm_synth_write(m, "m", p, tpath("seed-a"), NULL, &e) == PMM_OK, "%s", e.text);
	CHECK(pmm_synth_write(m, "m", p, tpath("seed-b"), NULL, &e) == PMM_OK, "%s", e.text);
	p->seed = 78;
	CHECK(pmm_synth_write(m, "m", p, tpath("seed-c"), NULL, &e) == PMM_OK, "%s", e.text);
	const char *files[] = {"campaign.ini", "runs.csv", "runs/h1.2-E01.csv", "runs/h1.2-A01.csv"};
	for (int i = 0; i < 4; i++) {
		char a[600], b[600], c[600];
		snprintf(a, sizeof a, "%s/%s", tpath("seed-a"), files[i]);
		snprintf(b, sizeof b, "%s/%s", tpath("seed-b"), files[i]);
		snprintf(c, sizeof c, "%s/%s", tpath("seed-c"), files[i]);
		CHECK(test_same_file(a, b), "same seed, %s differs", files[i]);
		if (i >= 2)
			CHECK(!test_same_file(a, c), "another seed, %s is the same", files[i]);
	}
	/* the run seed hashes the id: runs differ from each other */
	CHECK(pmm_synth_run_seed(1, "h1.2-A01") != pmm_synth_run_seed(1, "h1.2-A02"), "run seeds");
	pmm_synth_plan_free(p);
	pmm_model_free(m);
}

/* ---- the plan file ---- */

static const char plan_head[] =
	"[plan]\nname = t\ndepths = 11.9\nspeed = 0.5848 m/s\nfrequency = 0.3768\n"
	"[ship]\nlpp = 8.125 m\nbeam = 1.325\ndraught = 0.545\nmass = 4875.7 kg\n";

static int read_plan(const char *body, pmm_synth_plan **p, pmm_error *e)
{
	char text[4096];
	snprintf(text, sizeof text, "%s%s", plan_head, body);
	write_text("plan.ini", text);
	*p = NULL;
	return pmm_synth_plan_read(tpath("plan.ini"), p, e);
}

static void test_plan_file(void)
{
	pmm_synth_plan *p;
	pmm_error e = {0};
	int st = read_plan("[mode A]\ndrift = -20:10:20 deg\neta = 0.5, 1,\n  1.5\n"
			   "[mode D drift]\ndrift = 5\nr_amplitude = 0.1, 0.2\n"
			   "[mode E]\nsway_amplitude = 10, 20 cm\nyaw_amplitude = 0.05 rad, 4\n"
			   "[noise]\nyaw = 0.01\nX = 2 kgf\n[channels]\nyaw = heading deg\nX = Fx kN -1\n"
			   "[analysis]\nharmonics = 5\n", &p, &e);
	CHECK(st == PMM_OK, "plan: %s (line %ld)", e.text, e.line);
	if (st == PMM_OK) {
		CHECK(p->ngrid == 3, "%zu grids", p->ngrid);
		CHECK(p->grid[0].drift.n == 5 && fabs(p->grid[0].drift.v[4] - 20 * DEG) < 1e-15, "range");
		CHECK(p->grid[0].eta.n == 3 && p->grid[0].eta.v[2] == 1.5, "continued list: %zu", p->grid[0].eta.n);
		CHECK(p->grid[1].mode == 'D' && p->grid[1].yaw_kind == PMM_SYNTH_AMP_PRIME, "D grid");
		CHECK_NEAR(p->grid[2].sway.v[1], 0.2, 1e-15);
		CHECK_NEAR(p->grid[2].yaw.v[0], 0.05, 1e-15);      /* its own unit */
		CHECK_NEAR(p->grid[2].yaw.v[1], 4 * DEG, 1e-15);  /* the default unit */
		CHECK_NEAR(p->noise[PMM_CH_YAW], 0.01 * DEG, 1e-18);
		CHECK_NEAR(p->noise[PMM_CH_X], 2 * 9.80665, 1e-12);
		CHECK(p->channel[PMM_CH_X].mapped && p->channel[PMM_CH_X].factor == -1e3, "X map");
		pmm_model *m = esso_model();
		pmm_run_result res[24];
		size_t n = m ? sail(m, p, "mapped", res, 24) : 0;
		CHECK(n == 15 + 2 + 4, "%zu runs through the channel map", n);
		pmm_model_free(m);
	}
	pmm_synth_plan_free(p);

	struct {
		const char *body;
		int code;
		long line;
		const char *text;
	} bad[] = {
		{"[mode A]\ndrfit = 5\n", PMM_EPARSE, 12, "unknown key 'drfit'"},
		{"[mode Q]\ndrift = 5\n", PMM_EPARSE, 11, "unknown mode"},
		{"[mode A]\nfrequency = 1\n", PMM_EPARSE, 12, "unknown key 'frequency'"},
		{"[mode C]\neta = 1\n", PMM_EDATA, 11, "needs sway_amplitude"},
		{"[mode D]\nsway_amplitude = 0.1\nr_amplitude = 0.2\n", PMM_EDATA, 11, "both"},
		{"[mode A]\ndrift = 5 furlongs\n", PMM_EPARSE, 12, "unknown angle unit"},
		{"[mode A]\ndrift = 1:0:5\n", PMM_EPARSE, 12, "step"},
		{"[mode A]\n[noise]\nX = -1\n", PMM_EPARSE, 13, ">= 0"},
		{"[mode A]\n[bogus]\nx = 1\n", PMM_EPARSE, 12, "unknown section"},
		{"[mode A]\n[noise]\nX = 1\nX = 2\n", PMM_EPARSE, 14, "[noise] X is given twice, at lines 13 and 14"},
		{"[mode A]\n[plan]\nseed = 1\n", PMM_EPARSE, 12, "section [plan] is given twice, at lines 1 and 12"},
		{"[mode A]\n[noise]\nX = 1\n  2\n", PMM_EPARSE, 14, "an indented line cannot continue it"},
		{"[mode A]\ndrift = 1\ndrift = 2\n", PMM_EPARSE, 13, "[mode A] drift is given twice"},
		{"", PMM_EDATA, 0, "no runs"},
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		pmm_error_clear(&e);
		st = read_plan(bad[i].body, &p, &e);
		CHECK(st == bad[i].code && p == NULL, "bad plan %zu: status %d (%s)", i, st, e.text);
		CHECK(e.line == bad[i].line, "bad plan %zu: line %ld, expected %ld (%s)", i, e.line,
		      bad[i].line, e.text);
		CHECK(strstr(e.text, bad[i].text) != NULL, "bad plan %zu: '%s' lacks '%s'", i, e.text,
		      bad[i].text);
	}
	CHECK(pmm_synth_plan_read(tpath("no-such-plan.ini"), &p, &e) == PMM_EIO, "missing plan");
}

static void test_missing_condition(void)
{
	pmm_model *m = esso_model();
	if (!m)
		return;
	pmm_synth_plan *p = new_plan(2.0, W);  /* the paper tested 2.0 but gave no table */
	test_add_grid(p, 'A');
	pmm_error e = {0};
	int st = pmm_synth_write(m, "m", p, tpath("missing"), NULL, &e);
	CHECK(st == PMM_ENOTFOUND, "status %d", st);
	CHECK(strstr(e.text, "h/T 2") && strstr(e.text, "h/T 11.9"), "message: %s", e.text);
	p->depths.v[0] = 11.9;
	p->speed = 0.2848;  /* Fn 0.0319 has only the astern overlay */
	st = pmm_synth_write(m, "m", p, tpath("missing"), NULL, &e);
	CHECK(st == PMM_ENOTFOUND, "astern only: status %d", st);
	pmm_synth_planned *runs = NULL;
	size_t n = 0;
	p->all_depths = 1;
	p->speed = U;
	CHECK(pmm_synth_expand(m, p, &runs, &n, &e) == PMM_OK && n == 3, "all depths: %zu", n);
	free(runs);
	pmm_synth_plan_free(p);
	pmm_model_free(m);
}

int main(void)
{
	static check_step *const steps[] = {test_kinematics, test_linear_exact, test_static_exact,
					    test_esso_small, test_noise, test_reproducible, test_plan_file,
					    test_missing_condition};
	return test_tmpdir_main(tmp, sizeof tmp, "synth", CHECK_STEPS(steps));
}
