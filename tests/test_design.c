/* Design matrices: the numerical describing functions against their closed
 * forms. In pure sway v' = v'a cos(wt): the first harmonic of v'^3 is
 * 3/4 v'a^3 cos, of v'|v'| it is 8/(3 pi) v'a^2 cos, the mean of |v'| is
 * 2/pi v'a, the mean of v'^2 is v'a^2/2; in pure yaw with psi = psia cos(wt),
 * r' = -r'a sin(wt) and r.' = -r.'a cos(wt). Also: a steady run's row is the
 * terms at its state, and rebuilt time rows reproduce the force harmonics. */
#include "check.h"

#include <pmm/design.h>
#include <string.h>

static const double L = 8.125, U = 0.5848, W = 0.3768;

static pmm_term term(const char *s)
{
	pmm_term t;
	pmm_term_parse(s, &t, NULL);
	return t;
}

/* A result of mode at the test's U and L, carriage at constant speed U,
 * everything else zero. */
static pmm_run_result result_of(char mode)
{
	pmm_run_result r;
	memset(&r, 0, sizeof r);
	r.mode = mode;
	r.U = U;
	r.lpp = L;
	r.motion.speed_const = U;
	return r;
}

/* A pure-sway result: y0 = ya sin(wt), origin t0 = 0. */
static pmm_run_result sway_result(double ya)
{
	pmm_run_result r = result_of('C');
	r.omega = W;
	r.eta = 1.0;
	r.motion.has_sway = 1;
	r.motion.sway.K = 1;
	r.motion.sway.omega = W;
	r.motion.sway.b[1] = ya;
	r.fy.K = 3;
	r.fy.omega = W;
	r.fy.c0 = 0.001;
	r.fy.a[1] = 0.02;
	r.fy.b[1] = -0.01;
	r.fy.a[3] = 0.003;
	r.fx = r.fn_ = r.fy;
	return r;
}

static void sway_describing_functions(void)
{
	const double ya = 0.3, va = ya * W / U;
	pmm_run_result r = sway_result(ya);
	double mean, a[4], b[4];
	pmm_term v3 = term("vvv"), vav = term("v|v|"), av = term("|v|"), vv = term("vv"), vd = term("v.");
	pmm_design_term_harmonics(&r, &v3, 3, &mean, a, b);
	CHECK_NEAR(a[1], 0.75 * va * va * va, 1e-14);
	CHECK_NEAR(a[3], 0.25 * va * va * va, 1e-14);
	CHECK_NEAR(b[1], 0, 1e-14);
	CHECK_NEAR(mean, 0, 1e-14);
	pmm_design_term_harmonics(&r, &vav, 3, &mean, a, b);
	CHECK_NEAR(a[1], 8.0 / (3 * M_PI) * va * va, 1e-9 * va * va);
	pmm_design_term_harmonics(&r, &av, 1, &mean, a, b);
	/* |v'| has kinks: the trapezoidal rule converges as J^-2 there (about
	 * 8e-7 relative at J = 2048), far below any measurement's scatter */
	CHECK_NEAR(mean, 2 / M_PI * va, 1e-6 * va);
	pmm_design_term_harmonics(&r, &vv, 2, &mean, a, b);
	CHECK_NEAR(mean, va * va / 2, 1e-15);
	CHECK_NEAR(a[2], va * va / 2, 1e-15);
	pmm_design_term_harmonics(&r, &vd, 1, &mean, a, b);
	CHECK_NEAR(b[1], -ya * W * W * L / (U * U), 1e-14);

	/* harmonic rows: mean, cos 1, sin 1 */
	pmm_term terms[2] = {term("v"), term("v.")};
	pmm_design *d = pmm_design_new(PMM_EQ_Y, terms, 2);
	CHECK(d && pmm_design_add_harmonic(d, &r, 0, 1, 1) == PMM_OK && d->n == 3, "3 rows");
	if (d && d->n == 3) {
		CHECK_NEAR(d->X[2], va, 1e-14);                              /* v, cos row */
		CHECK_NEAR(d->X[5], -ya * W * W * L / (U * U), 1e-14);         /* v., sin row */
		CHECK(d->y[1] == r.fy.a[1] && d->y[2] == r.fy.b[1] && d->y[0] == r.fy.c0, "responses");
		CHECK(d->row[1].kind == 'c' && d->row[2].kind == 's' && d->row[0].kind == 'm', "kinds");
	}
	pmm_design_free(d);

	/* rebuilt time rows: the force from its harmonics at 4 instants */
	pmm_term one = term("0");
	d = pmm_design_new(PMM_EQ_Y, &one, 1);
	CHECK(d && pmm_design_add_rebuilt(d, &r, 0, 3, 4) == PMM_OK && d->n == 4, "4 rebuilt rows");
	if (d && d->n == 4) {
		/* at wt = pi/2: c0 + b1 - ... cos(3 pi/2) = 0 */
		CHECK_NEAR(d->y[1], r.fy.c0 + r.fy.b[1], 1e-15);
		CHECK_NEAR(d->y[0], r.fy.c0 + r.fy.a[1] + r.fy.a[3], 1e-15);
		CHECK_NEAR(d->X[0], 1.0, 0);
	}
	pmm_design_free(d);
}

static void yaw_describing_functions(void)
{
	/* psi = psia cos(wt) with a small amplitude, straight carriage, no sway */
	pmm_run_result r = result_of('D');
	r.omega = W;
	r.motion.has_yaw = 1;
	r.motion.yaw.K = 1;
	r.motion.yaw.omega = W;
	r.motion.yaw.a[1] = 0.1;
	r.fy.K = 1;
	r.fy.omega = W;
	const double ra = 0.1 * W * L / U, rda = 0.1 * W * W * L * L / (U * U);
	double mean, a[2], b[2];
	pmm_term tr = term("r"), trd = term("r.");
	pmm_design_term_harmonics(&r, &tr, 1, &mean, a, b);
	CHECK_NEAR(b[1], -ra, 1e-14);
	pmm_design_term_harmonics(&r, &trd, 1, &mean, a, b);
	CHECK_NEAR(a[1], -rda, 1e-14);
}

static void steady_rows(void)
{
	pmm_run_result r = result_of('A');
	r.beta = -0.2;
	r.delta = 0.1;
	r.eta = 1.5;
	r.motion.yaw_const = r.beta;
	r.N.mean = 0.004;
	pmm_term terms[3] = {term("v"), term("vn"), term("d|d|")};
	pmm_design *d = pmm_design_new(PMM_EQ_N, terms, 3);
	CHECK(d && pmm_design_add_steady(d, &r, 7) == PMM_OK && d->n == 1, "one steady row");
	if (d && d->n == 1) {
		CHECK_NEAR(d->X[0], sin(0.2), 1e-15);   /* v' = -sin(beta) */
		CHECK_NEAR(d->X[1], 1.5 * sin(0.2), 1e-15);
		CHECK_NEAR(d->X[2], 0.01, 1e-15);
		CHECK(d->y[0] == 0.004 && d->row[0].run == 7, "response and run");
	}
	pmm_design_free(d);
}

int main(void)
{
	static check_step *const steps[] = {sway_describing_functions, yaw_describing_functions, steady_rows};
	return check_run(CHECK_STEPS(steps));
}
