/* Closed-form checks of the simulator (lib/sim*.c) on synthetic ships
 * (testdata/sim/): the steady turning rate of a linear model against
 * r'/delta = -(Y'v N'd - N'v Y'd) / C; the stability criterion
 * C = Y'v N'r - N'v (Y'r - m') against the simulated growth of a yaw
 * disturbance (the unstable eigenvalue of the linear sway-yaw system with
 * added mass) and against the loop of the spiral; straight running at
 * eta = 1 keeping its speed; a symmetric ship turning identically to port
 * and starboard; Froude scaling between model and full scale. */
#include "check.h"
#include "simcase.h"

#include <pmm/sim.h>

#include <math.h>
#include <string.h>

#define SIM_DIR PMM_SOURCE_DIR "/testdata/sim/"

static pmm_model *model_;

static pmm_sim_ship *ship(const char *file)
{
	pmm_error err = {0};
	pmm_model_free(model_);
	model_ = NULL;
	int st = pmm_model_read(file, &model_, &err);
	CHECK(st == PMM_OK, "read %s: %s", file, err.text);
	if (st)
		return NULL;
	return test_sim_ship(model_, 0);
}

/* A run of the simulator: its ship, the configuration and the manoeuvre (the
 * library's defaults until the test changes them), and the result, reused
 * from run to run. */
struct sim_case {
	pmm_sim_ship *s;
	pmm_sim_config c;
	pmm_sim_manoeuvre m;
	pmm_sim_result r;
};

/* The ship of file and a run of manoeuvre kind at the defaults; 0 when
 * there is no ship (a failed check, nothing to free). */
static int start(struct sim_case *k, const char *file, int kind)
{
	k->s = ship(file);
	pmm_sim_config_default(&k->c);
	pmm_sim_manoeuvre_default(&k->m, kind);
	pmm_sim_result_init(&k->r);
	return k->s != NULL;
}

static int run(struct sim_case *k)
{
	return pmm_sim_run(k->s, &k->c, &k->m, &k->r);
}

static void finish(struct sim_case *k)
{
	pmm_sim_result_free(&k->r);
	pmm_sim_ship_free(k->s);
}

/* Steady turn of a linear model: with the centripetal term m' r' of
 * eq. (5) the sway and yaw equations are linear in (v', r', delta) whatever
 * the speed, so the simulated steady r' is the closed form. */
static void test_steady_turning_rate(void)
{
	struct sim_case k;
	if (!start(&k, SIM_DIR "linear-stable.csv", PMM_SIM_TURN))
		return;
	pmm_sim_linear lin;
	pmm_sim_linearise(k.s, &lin);
	CHECK_REL(lin.C, -2000e-5 * -400e-5 - (-400e-5) * (500e-5 - 1800e-5), 1e-6);
	CHECK_REL(lin.r_per_delta, -(-2000e-5 * -150e-5 - (-400e-5) * 300e-5) / lin.C, 1e-9);
	k.c.paper_rigid_body = 1;
	k.m.rudder = 5.0;
	k.m.heading_end = 1080.0;
	int st = run(&k);
	CHECK(st == PMM_OK, "turn: %s", k.r.message);
	/* starboard: the model's delta is -5 deg (helm -1), r' > 0 */
	double expect = lin.r_per_delta * (-5.0 * M_PI / 180.0);
	CHECK_REL(pmm_sim_result_get(&k.r, "steady r'"), expect, 1e-6);
	/* the exact centripetal term m' (u/U) r' differs by cos(beta) only */
	k.c.paper_rigid_body = 0;
	st = run(&k);
	CHECK(st == PMM_OK, "turn exact: %s", k.r.message);
	CHECK_REL(pmm_sim_result_get(&k.r, "steady r'"), expect, 0.02);
	finish(&k);
}

/* The largest eigenvalue of M^-1 A for the linear sway-yaw system,
 * M = [m - Yv., -Yr.; -Nv., Iz - Nr.], A = [Yv, Yr - m; Nv, Nr]
 * (non-dimensional time t' = t U / L). */
static double unstable_root(const pmm_sim_linear *l, double m, double Iz)
{
	double M[2][2] = { { m + 1500e-5, 50e-5 }, { 30e-5, Iz + 80e-5 } };
	double A[2][2] = { { l->Yv, l->Yr - m }, { l->Nv, l->Nr } };
	double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
	double B[2][2] = {
		{ (M[1][1] * A[0][0] - M[0][1] * A[1][0]) / det, (M[1][1] * A[0][1] - M[0][1] * A[1][1]) / det },
		{ (-M[1][0] * A[0][0] + M[0][0] * A[1][0]) / det, (-M[1][0] * A[0][1] + M[0][0] * A[1][1]) / det },
	};
	double tr = B[0][0] + B[1][1], dt = B[0][0] * B[1][1] - B[0][1] * B[1][0];
	return 0.5 * (tr + sqrt(tr * tr - 4 * dt));
}

/* C < 0: a small rudder pulse grows at the unstable eigenvalue, and the
 * linear ship has no bounded turn: the simulation reports a runaway. */
static void test_stability_criterion(void)
{
	struct sim_case k;
	if (!start(&k, SIM_DIR "linear-unstable.csv", PMM_SIM_STRAIGHT))
		return;
	pmm_sim_linear lin;
	pmm_sim_linearise(k.s, &lin);
	CHECK(lin.C < 0, "C = %g", lin.C);
	double sigma = unstable_root(&lin, 1800e-5, 112.5e-5);
	CHECK(sigma > 0, "unstable root %g", sigma);
	k.c.record_dt = 1.0;
	k.m.rudder = 1e-6; /* deg: a disturbance, amplitudes stay linear */
	k.m.hold = 40.0;
	int st = run(&k);
	CHECK(st == PMM_OK, "straight: %s", k.r.message);
	/* growth rate of r between two late samples, against sigma U / L */
	size_t n = k.r.nsample;
	CHECK(n > 300, "%zu samples", n);
	if (n > 300) {
		const pmm_sim_sample *a = &k.r.sample[n - 201], *b = &k.r.sample[n - 1];
		double g = log(b->r / a->r) / (b->t - a->t);
		CHECK_REL(g, sigma * k.r.U_app / k.r.L, 1e-3);
	}
	pmm_sim_manoeuvre_default(&k.m, PMM_SIM_TURN);
	k.c.record_dt = 0.0;
	k.c.paper_rigid_body = 1;
	st = run(&k);
	CHECK(st == PMM_EDIVERGE, "unstable linear ship: %d %s", st, k.r.message);
	/* the turn tightens until the yaw rate or the speed runs away */
	CHECK(strstr(k.r.message, "ran away") || strstr(k.r.message, "collapsed"), "message: %s",
	      k.r.message);
	finish(&k);
}

/* The sign of C predicts the loop: none for the stable ship, one for the
 * unstable ship, in the direct spiral and in the reverse spiral alike. */
static void test_spiral_loop(void)
{
	const char *files[2] = { SIM_DIR "cubic-stable.csv", SIM_DIR "cubic-unstable.csv" };
	for (int i = 0; i < 2; i++) {
		struct sim_case k;
		if (!start(&k, files[i], PMM_SIM_SPIRAL))
			return;
		pmm_sim_linear lin;
		pmm_sim_linearise(k.s, &lin);
		k.m.spiral_max = 8.0;
		int st = run(&k);
		CHECK(st == PMM_OK, "spiral: %s", k.r.message);
		double wd = pmm_sim_result_get(&k.r, "loop width");
		double hd = pmm_sim_result_get(&k.r, "loop height");
		pmm_sim_manoeuvre_default(&k.m, PMM_SIM_REVERSE_SPIRAL);
		k.m.spiral_max = 0.3;
		st = run(&k);
		CHECK(st == PMM_OK, "reverse spiral: %s", k.r.message);
		double wr = pmm_sim_result_get(&k.r, "loop width");
		double hr = pmm_sim_result_get(&k.r, "loop height");
		if (lin.C > 0) {
			CHECK(wd == 0 && wr == 0 && hr == 0, "C > 0: no loop (%g %g %g)", wd, wr, hr);
		} else {
			CHECK(wd > 0 && wr > 0 && hr > 0, "C < 0: loop (%g %g %g)", wd, wr, hr);
			/* the direct loop is the reverse one to the rudder step */
			CHECK(fabs(wd - wr) <= 1.0 + 1e-9, "width direct %g reverse %g", wd, wr);
			CHECK_REL(hd, hr, 0.05);
		}
		finish(&k);
	}
}

static void test_straight_keeps_speed(void)
{
	struct sim_case k;
	if (!start(&k, SIM_DIR "linear-stable.csv", PMM_SIM_STRAIGHT))
		return;
	k.m.hold = 50.0;
	int st = run(&k);
	CHECK(st == PMM_OK, "straight: %s", k.r.message);
	CHECK_NEAR(pmm_sim_result_get(&k.r, "speed ratio"), 1.0, 1e-12);
	CHECK_NEAR(pmm_sim_result_get(&k.r, "heading change"), 0.0, 1e-12);
	CHECK_REL(pmm_sim_result_get(&k.r, "distance"), 50.0 * k.r.L, 1e-9);
	finish(&k);
}

static void test_port_starboard_symmetry(void)
{
	pmm_sim_ship *s = ship(SIM_DIR "cubic-stable.csv");
	if (!s)
		return;
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	const int kinds[2] = { PMM_SIM_TURN, PMM_SIM_ZIGZAG };
	for (int k = 0; k < 2; k++) {
		pmm_sim_manoeuvre m;
		pmm_sim_manoeuvre_default(&m, kinds[k]);
		if (kinds[k] == PMM_SIM_TURN)
			m.rudder = 20.0;
		pmm_sim_result a, b;
		pmm_sim_result_init(&a);
		pmm_sim_result_init(&b);
		int sa = pmm_sim_run(s, &c, &m, &a);
		m.side = -1;
		int sb = pmm_sim_run(s, &c, &m, &b);
		CHECK(sa == PMM_OK && sb == PMM_OK, "%s: %s / %s", pmm_sim_kind_name(kinds[k]), a.message,
		      b.message);
		CHECK(a.nmeasure == b.nmeasure && a.nmeasure > 5, "%zu vs %zu measures", a.nmeasure, b.nmeasure);
		for (size_t i = 0; i < a.nmeasure && i < b.nmeasure; i++)
			CHECK(fabs(a.measure[i].value - b.measure[i].value) <=
				      1e-9 * fmax(1.0, fabs(a.measure[i].value)),
			      "%s: starboard %.17g port %.17g", a.measure[i].name, a.measure[i].value,
			      b.measure[i].value);
		pmm_sim_result_free(&a);
		pmm_sim_result_free(&b);
	}
	pmm_sim_ship_free(s);
}

/* Froude scaling: lengths go with lambda, times with sqrt(lambda). */
static void test_froude_scaling(void)
{
	pmm_sim_ship *s = ship(SIM_DIR "cubic-stable.csv");
	if (!s)
		return;
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_TURN);
	pmm_sim_result full, model;
	pmm_sim_result_init(&full);
	pmm_sim_result_init(&model);
	pmm_sim_run(s, &c, &m, &full);
	c.full_scale = 0;
	pmm_sim_run(s, &c, &m, &model);
	CHECK_REL(full.L, 25.0 * model.L, 1e-15);
	CHECK_REL(pmm_sim_result_get(&full, "advance"), 25.0 * pmm_sim_result_get(&model, "advance"), 1e-7);
	CHECK_REL(pmm_sim_result_get(&full, "tactical diameter"),
		  25.0 * pmm_sim_result_get(&model, "tactical diameter"), 1e-7);
	CHECK_REL(pmm_sim_result_get(&full, "time to 90 deg"),
		  5.0 * pmm_sim_result_get(&model, "time to 90 deg"), 1e-7);
	/* the turn to 360 deg is not steady yet (docs/simulation.md, "Steady"): its end values */
	CHECK(isnan(pmm_sim_result_get(&full, "steady speed")), "not called steady");
	CHECK_REL(pmm_sim_result_get(&full, "speed at end"), 5.0 * pmm_sim_result_get(&model, "speed at end"), 1e-7);
	CHECK_REL(pmm_sim_result_get(&full, "yaw rate at end"), pmm_sim_result_get(&model, "yaw rate at end") / 5.0,
		  1e-7);
	/* an acceleration is the same at both scales (speeds x 5, times x 5) */
	CHECK_REL(pmm_sim_result_get(&full, "rate of change of speed at end"),
		  pmm_sim_result_get(&model, "rate of change of speed at end"), 1e-5);
	pmm_sim_result_free(&full);
	pmm_sim_result_free(&model);
	pmm_sim_ship_free(s);
}

int main(void)
{
	test_steady_turning_rate();
	test_stability_criterion();
	test_spiral_loop();
	test_straight_keeps_speed();
	test_port_starboard_symmetry();
	test_froude_scaling();
	pmm_model_free(model_);
	return CHECK_DONE();
}
