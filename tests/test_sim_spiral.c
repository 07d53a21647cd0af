/* The direct spiral's steady points against the steady-turn equations
 * solved directly (issue 16). Independent of the simulator: the equations
 * of docs/simulation.md ("Equations of motion") with the accelerations set
 * to zero, written here from the model's forces (pmm_model_eval) and mass
 * properties,
 *     X' + m' (v' r' + x'G r'^2) = 0,  Y' - m' (u/U) r' = 0,
 *     N' - m' x'G (u/U) r' = 0,        u/U = sqrt(1 - v'^2),
 *     u' = (U/U0) u/U - 1,  eta = (n/n0) / ((U/U0) u/U),
 * are solved by GSL's hybrid root finder for (U/U0, v', delta) at each r'
 * of a fine grid, with continuation in r' (which passes the folds of the
 * loop, where delta(r') turns round). Every point the direct spiral marks
 * steady must lie on that curve: at its rudder angle, the crossing nearest
 * its r' must agree within 1 % in r' and in speed, at every depth. The
 * pull-out's residual r' (rudder amidships) is checked the same way, and a
 * hold too short for it to settle reports "not settled" instead. */
#include "check.h"

#include <pmm/sim.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ESSO PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv"
#define NGRID 1201 /* r' from -0.6 to 0.6 */

typedef struct eq_ctx {
	const pmm_model_compiled *c;
	double m, xg, rate, rp;
} eq_ctx;

static int steady_f(const gsl_vector *x, void *p, gsl_vector *f)
{
	const eq_ctx *e = p;
	double Ur = gsl_vector_get(x, 0), v = gsl_vector_get(x, 1), d = gsl_vector_get(x, 2);
	if (!(Ur > 0.0) || !(fabs(v) < 1.0))
		return GSL_EDOM;
	double cb = sqrt(1.0 - v * v);
	pmm_state s = { 0 };
	s.u = Ur * cb - 1.0;
	s.v = v;
	s.r = e->rp;
	s.d = d;
	s.n = e->rate / (Ur * cb);
	double F[3];
	pmm_model_eval(e->c, &s, F);
	gsl_vector_set(f, 0, F[0] + e->m * (v * e->rp + e->xg * e->rp * e->rp));
	gsl_vector_set(f, 1, F[1] - e->m * cb * e->rp);
	gsl_vector_set(f, 2, F[2] - e->m * e->xg * cb * e->rp);
	return GSL_SUCCESS;
}

/* Solves at e->rp from x (in/out). 0 on success. */
static int solve(gsl_multiroot_fsolver *s, eq_ctx *e, double x[3])
{
	gsl_multiroot_function F = { steady_f, 3, e };
	gsl_vector_view xv = gsl_vector_view_array(x, 3);
	if (gsl_multiroot_fsolver_set(s, &F, &xv.vector))
		return -1;
	for (int it = 0; it < 200; it++) {
		if (gsl_multiroot_fsolver_iterate(s))
			break;
		if (gsl_multiroot_test_residual(s->f, 1e-15) == GSL_SUCCESS)
			break;
	}
	/* forces are of order 1e-3: 1e-10 is a relative 1e-7, far inside the 1 % */
	if (gsl_multiroot_test_residual(s->f, 1e-10) != GSL_SUCCESS)
		return -1;
	for (int i = 0; i < 3; i++)
		x[i] = gsl_vector_get(s->x, i);
	return 0;
}

typedef struct curve {
	double rp[NGRID], U[NGRID], v[NGRID], d[NGRID];
	int ok[NGRID];
} curve;

/* The steady curve by continuation from straight running, both ways. */
static void trace(gsl_multiroot_fsolver *s, eq_ctx *e, double rate, curve *cv)
{
	int mid = NGRID / 2;
	for (int dir = -1; dir <= 1; dir += 2) {
		double x[3] = { rate, 0.0, 0.0 };
		for (int i = mid; i >= 0 && i < NGRID; i += dir) {
			e->rp = (i - mid) * 0.001;
			cv->rp[i] = e->rp;
			cv->ok[i] = !solve(s, e, x) && x[0] > 0.05;
			if (!cv->ok[i]) {
				for (int j = i; j >= 0 && j < NGRID; j += dir)
					cv->ok[j] = 0;
				break;
			}
			cv->U[i] = x[0];
			cv->v[i] = x[1];
			cv->d[i] = x[2];
		}
	}
}

/* On the curve, the crossing of delta = d nearest r' = rp, refined by
 * bisection in r' (each step a root solve). *rp_out, *U_out; 0 if found. */
static int crossing(gsl_multiroot_fsolver *s, eq_ctx *e, const curve *cv, double d, double rp, double *rp_out,
		    double *U_out)
{
	int best = -1;
	for (int i = 0; i + 1 < NGRID; i++) {
		if (!cv->ok[i] || !cv->ok[i + 1] || (cv->d[i] - d) * (cv->d[i + 1] - d) > 0.0)
			continue;
		if (best < 0 || fabs(cv->rp[i] - rp) < fabs(cv->rp[best] - rp))
			best = i;
	}
	if (best < 0)
		return -1;
	double a = cv->rp[best], b = cv->rp[best + 1], ga = cv->d[best] - d;
	double x[3] = { cv->U[best], cv->v[best], cv->d[best] }, xb[3];
	memcpy(xb, x, sizeof xb);
	/* to 1e-9 in r'; delta|delta| is not smooth at delta = 0, where the
	 * root finder may stall: a bracket that narrow is then kept */
	while (b - a > 1e-9) {
		double c = 0.5 * (a + b);
		double y[3] = { x[0], x[1], x[2] };
		e->rp = c;
		if (solve(s, e, y)) {
			if (b - a > 1e-6)
				return -1;
			break;
		}
		if ((y[2] - d) * ga > 0.0) {
			a = c;
			ga = y[2] - d;
			memcpy(x, y, sizeof x);
		} else {
			b = c;
		}
		memcpy(xb, y, sizeof xb);
	}
	*rp_out = 0.5 * (a + b);
	*U_out = xb[0];
	return 0;
}

static void test_depth(double h_T, double spiral_max)
{
	pmm_model *m = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	if (!m)
		return;
	size_t ci;
	CHECK(pmm_model_find(m, h_T, 0.0655, PMM_REGIME_AHEAD, 1e-9, &ci) == PMM_OK, "h/T %g", h_T);
	pmm_sim_ship *ship = NULL;
	pmm_model_compiled *cm = NULL;
	CHECK(pmm_sim_ship_new(m, ci, &ship, &err) == PMM_OK, "%s", err.text);
	CHECK(pmm_model_compile(m, ci, PMM_MODEL_NO_OVERLAY, &cm) == PMM_OK, "compile");
	const pmm_condition *cd = pmm_model_condition(m, ci);
	eq_ctx e = { cm, cd->mass[PMM_MASS_M].value, cd->mass[PMM_MASS_XG].value, 1.0, 0.0 };
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(ship, &in);
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_sim_manoeuvre man;
	pmm_sim_manoeuvre_default(&man, PMM_SIM_SPIRAL);
	man.spiral_max = spiral_max;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	int st = pmm_sim_run(ship, &c, &man, &r);
	CHECK(st == PMM_OK, "h/T %g spiral: %s", h_T, r.message);
	gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 3);
	curve *cv = malloc(sizeof *cv);
	trace(s, &e, 1.0, cv);
	double Ufull = in.U0 * sqrt(in.scale);
	size_t nsteady = 0, nbad = 0;
	double worst_r = 0, worst_U = 0;
	for (size_t i = 0; i < r.nspiral; i++) {
		const pmm_sim_spiral_point *p = &r.spiral[i];
		if (!p->steady)
			continue;
		nsteady++;
		double rp, U;
		if (crossing(s, &e, cv, p->delta, p->rp, &rp, &U)) {
			nbad++;
			CHECK(0, "h/T %g: no steady state at delta %g deg", h_T, p->delta * 180 / M_PI);
			continue;
		}
		double er = fabs(p->rp - rp) / fmax(fabs(rp), 1e-2), eU = fabs(p->U / Ufull - U) / U;
		worst_r = fmax(worst_r, er);
		worst_U = fmax(worst_U, eU);
		if (er > 0.01 || eU > 0.01) {
			nbad++;
			CHECK(0, "h/T %g delta %g deg branch %d: r' %.5f against %.5f, U/U0 %.5f against %.5f", h_T,
			      p->delta * 180 / M_PI, p->branch, p->rp, rp, p->U / Ufull, U);
		}
	}
	size_t npoints = r.nspiral;
	/* the pull-out's residual yaw rate is a steady state at delta = 0 */
	pmm_sim_manoeuvre_default(&man, PMM_SIM_PULLOUT);
	st = pmm_sim_run(ship, &c, &man, &r);
	double res_rp = pmm_sim_result_get(&r, "residual r'"), rp0, U0;
	CHECK(st == PMM_OK && !isnan(res_rp), "h/T %g pull-out settles: %s", h_T, r.message);
	/* residual r' is signed positive to the side of the turn (starboard here) */
	if (!crossing(s, &e, cv, 0.0, res_rp, &rp0, &U0))
		CHECK(fabs(res_rp - rp0) <= 0.01 * fabs(rp0) + 1e-4, "h/T %g residual r' %.5f against %.5f", h_T,
		      res_rp, rp0);
	else
		CHECK(0, "h/T %g: no steady state at delta 0", h_T);
	man.hold = 5.0;
	st = pmm_sim_run(ship, &c, &man, &r);
	CHECK(st == PMM_OK && isnan(pmm_sim_result_get(&r, "residual r'")) &&
		      !isnan(pmm_sim_result_get(&r, "r' at end (not settled)")),
	      "h/T %g: a 5 L/U hold does not settle", h_T);
	printf("h/T %g, spiral to %g deg: %zu of %zu points steady, worst r' %.2g, speed %.2g (relative), %zu off\n",
	       h_T, spiral_max, nsteady, npoints, worst_r, worst_U, nbad);
	CHECK(nsteady >= npoints * 9 / 10, "nearly all points settle (%zu of %zu)", nsteady, npoints);
	free(cv);
	gsl_multiroot_fsolver_free(s);
	pmm_sim_result_free(&r);
	pmm_model_compiled_free(cm);
	pmm_sim_ship_free(ship);
	pmm_model_free(m);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_depth(11.9, 6.0); /* the case of the issue: 11 of 21 were off by > 1 % */
	test_depth(11.9, 25.0);
	test_depth(1.5, 25.0);
	test_depth(1.2, 25.0);
	return CHECK_DONE();
}
