/* Spiral manoeuvres. The direct spiral (Dieudonne) is sailed: the rudder
 * steps from delta_max to starboard down to delta_max to port and back, each
 * angle held until the yaw rate settles; an unstable ship keeps turning the
 * old way for a while (the hysteresis loop), whose width and height are read
 * from where the two branches disagree, to the resolution of the step. The
 * reverse spiral (Bech) is taken in its ideal form: for each steady yaw rate
 * r' the steady rudder angle (and speed, drift) solved from the equations of
 * motion with zero accelerations, Newton with continuation in r'; that curve
 * goes through the unstable branch, so its folds give the loop exactly. */
#include "grow.h"
#include "sim_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SIM_STEADY_AGREE 2e-3  /* with the steady-turn equations' solution */

static int add_point(pmm_sim_result *r, const pmm_sim_spiral_point *p)
{
	pmm_sim_spiral_point *q = pmm_grow(r->spiral, r->nspiral, &r->cap_spiral_, sizeof *q, 64);
	if (!q)
		return sim_fail(r, PMM_ENOMEM, "out of memory for the spiral");
	r->spiral = q;
	r->spiral[r->nspiral++] = *p;
	return PMM_OK;
}

/* ---- reverse spiral: steady states ---- */

typedef struct steady_ctx {
	sim_eom e;
	double rate;     /* n / n0 */
	double rp;       /* the fixed r' (reverse spiral) */
	int fix_rudder;  /* 1: delta fixed at d, x[2] is r' (direct spiral) */
	double d;
} steady_ctx;

/* The prime state of a steady turn at x = (U / U0, v', delta), or at
 * x = (U / U0, v', r') with the rudder fixed. */
static void steady_state(const steady_ctx *c, const double x[3], pmm_state *s)
{
	double cb = sqrt(1.0 - x[1] * x[1]);
	memset(s, 0, sizeof *s);
	s->u = x[0] * cb - 1.0;
	s->v = x[1];
	s->r = c->fix_rudder ? x[2] : c->rp;
	s->d = c->fix_rudder ? c->d : x[2];
	s->n = c->rate / (x[0] * cb);
}

/* Residual: the prime accelerations at x = (U / U0, v', delta). */
static int residual(const steady_ctx *c, const double x[3], double f[3])
{
	if (!(x[0] > 0.0) || !(fabs(x[1]) < 1.0))
		return -1;
	pmm_state s;
	steady_state(c, x, &s);
	return sim_eom_solve(&c->e, &s, sqrt(1.0 - x[1] * x[1]), f);
}

/* A steady point of the curve, checked against the tested range. */
static int add_steady(const steady_ctx *c, const pmm_sim_ship_info *in, const double x[3],
		      pmm_sim_result *res)
{
	pmm_sim_spiral_point p = { x[2], c->rp, x[0] * c->e.U0, -asin(x[1]), 0, 1, 0 };
	pmm_state s;
	steady_state(c, x, &s);
	sim_range_point(res, in, &s, p.beta, &p.outside);
	return add_point(res, &p);
}

static int solve3x3(double J[3][3], const double b[3], double dx[3])
{
	double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
		     J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
		     J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
	if (!(fabs(det) > 1e-300))
		return -1;
	for (int k = 0; k < 3; k++) {
		double M[3][3];
		memcpy(M, J, sizeof M);
		for (int i = 0; i < 3; i++)
			M[i][k] = b[i];
		dx[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
			 M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
			 M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
	}
	return 0;
}

static int newton(const steady_ctx *c, double x[3])
{
	for (int it = 0; it < 50; it++) {
		double f[3], J[3][3];
		if (residual(c, x, f))
			return -1;
		double nf = fabs(f[0]) + fabs(f[1]) + fabs(f[2]);
		if (nf < 1e-14)
			return 0;
		for (int j = 0; j < 3; j++) {
			double xp[3] = { x[0], x[1], x[2] }, fp[3];
			double h = 1e-7 * fmax(1.0, fabs(x[j]));
			xp[j] += h;
			if (residual(c, xp, fp))
				return -1;
			for (int i = 0; i < 3; i++)
				J[i][j] = (fp[i] - f[i]) / h;
		}
		double dx[3], mf[3] = { -f[0], -f[1], -f[2] };
		if (solve3x3(J, mf, dx))
			return -1;
		for (int j = 0; j < 3; j++)
			x[j] += dx[j];
		if (fabs(dx[0]) + fabs(dx[1]) + fabs(dx[2]) < 1e-13)
			return 0;
	}
	return -1;
}

/* ---- direct spiral ---- */

/* The loop of a direct spiral: where the branch down and the branch up
 * give steady yaw rates of opposite sign at the same rudder angle. Its
 * width is a multiple of the step (0: narrower than the step, or none; the
 * reverse spiral gives it exactly); its height is read at the steps. */
static void direct_loop(pmm_sim_result *res, int helm, double step)
{
	size_t n = res->nspiral, half = n / 2;
	double amin = INFINITY, amax = -INFINITY, height = 0.0;
	for (size_t i = 0; i < half; i++) {
		const pmm_sim_spiral_point *d = &res->spiral[i];
		for (size_t j = half; j < n; j++) {
			const pmm_sim_spiral_point *u = &res->spiral[j];
			/* opposite turns, each clearly away from zero (a stable
			 * ship's unsettled 1e-5 near delta = 0 is no loop) */
			if (!d->steady || !u->steady || fabs(u->delta - d->delta) > 1e-9 || d->rp * u->rp >= 0.0 ||
			    fabs(d->rp) < 1e-3 || fabs(u->rp) < 1e-3)
				continue;
			double a = helm * d->delta / SIM_DEG;
			amin = fmin(amin, a);
			amax = fmax(amax, a);
			height = fmax(height, fabs(d->rp - u->rp));
		}
	}
	int loop = amax >= amin;
	sim_measure(res, "loop width", loop ? amax - amin + step : 0.0, "deg");
	sim_measure(res, "loop height", height, "-");
	sim_measure(res, "rudder step", step, "deg");
}

/* Steadiness of a direct spiral point (docs/simulation.md, "Steady"): the
 * whole state is calm (sim_calm_update), and the steady-turn
 * equations at the held rudder, solved by Newton from the simulated state,
 * have a solution within SIM_STEADY_AGREE of it (relative in U and r', with
 * a floor of 1e-4 in r' and v'). The first alone passes where r'(t) turns
 * round while the speed still recovers, and leaves an offset of the rate
 * over the slowest decay rate; the second catches both. */
static int steady_agrees(const sim_run *R, const pmm_sim_sample *s)
{
	steady_ctx c = { 0 };
	c.e = R->eom;
	c.e.U0 = 1.0;
	c.e.L = 1.0;
	c.e.minv.valid = 0;
	c.rate = sim_ramp_value(&R->eom.engine, R->t);
	c.fix_rudder = 1;
	c.d = s->delta;
	double vp = s->v / s->U, x[3] = { s->U / R->eom.U0, vp, s->rp };
	if (newton(&c, x))
		return 0;
	double U = x[0] * R->eom.U0;
	return fabs(s->U - U) <= SIM_STEADY_AGREE * U &&
	       fabs(s->rp - x[2]) <= SIM_STEADY_AGREE * fabs(x[2]) + 1e-4 && fabs(vp - x[1]) <= 1e-4 + SIM_STEADY_AGREE * fabs(x[1]);
}

/* Holds the rudder (up to hold L/U) until the point is steady. */
static int settle(sim_run *R, double hold, int *steady)
{
	double t_end = R->t + hold * R->t_unit, dt = R->t_unit;
	sim_calm calm;
	sim_calm_reset(&calm);
	*steady = 0;
	/* a hold that is over but for the rounding of t (1e-12 s) is over */
	while (R->t < t_end - 1e-9 * R->t_unit) {
		int hit;
		int st = sim_run_until(R, fmin(R->t + dt, t_end), NULL, 0, &hit);
		if (st)
			return st;
		pmm_sim_sample s;
		sim_run_sample(R, &s);
		if (sim_calm_update(&calm, R) && steady_agrees(R, &s)) {
			*steady = 1;
			return PMM_OK;
		}
	}
	return PMM_OK;
}

int sim_spiral(sim_run *R, const pmm_sim_manoeuvre *m)
{
	double amax = m->spiral_max, step = m->spiral_step;
	if (!(step > 0.0) || !(amax > 0.0) || amax / step > 500)
		return sim_fail(R->res, PMM_ERANGE, "spiral: bad rudder range or step");
	int nstep = (int)floor(amax / step + 1e-9);
	for (int branch = 0; branch < 2; branch++) {
		for (int i = -nstep; i <= nstep; i++) {
			double a = (branch == 0 ? -i : i) * step;
			sim_run_rudder(R, R->helm * a * SIM_DEG);
			int steady;
			int st = settle(R, m->hold, &steady);
			if (st)
				return st;
			sim_run_mark(R, PMM_SIM_EV_STEADY);
			pmm_sim_sample s;
			sim_run_sample(R, &s);
			pmm_sim_spiral_point p = { s.delta, s.rp, s.U, s.beta, branch, steady, 0 };
			pmm_state ps;
			sim_eom_prime(&R->eom, R->t, R->y, &ps);
			sim_range_point(R->res, R->range_info, &ps, s.beta, &p.outside);
			if ((st = add_point(R->res, &p)))
				return st;
		}
	}
	direct_loop(R->res, R->helm, step);
	return PMM_OK;
}

static int cmp_rp(const void *a, const void *b)
{
	double x = ((const pmm_sim_spiral_point *)a)->rp;
	double y = ((const pmm_sim_spiral_point *)b)->rp;
	return (x > y) - (x < y);
}

/* r' where the curve a(r') (a = starboard rudder) passes a on [i0, i1). */
static double branch_rp(const pmm_sim_result *res, int helm, size_t i0,
			size_t i1, double a)
{
	for (size_t i = i0; i + 1 < i1; i++) {
		double a0 = helm * res->spiral[i].delta, a1 = helm * res->spiral[i + 1].delta;
		if ((a0 - a) * (a1 - a) <= 0.0 && a0 != a1)
			return res->spiral[i].rp + (a - a0) / (a1 - a0) *
				(res->spiral[i + 1].rp - res->spiral[i].rp);
	}
	return NAN;
}

/* Loop from the folds of a(r'): a local maximum (at r'_lo) and a local
 * minimum (at r'_hi) of the rudder angle on the curve sorted by r'. */
static void reverse_loop(pmm_sim_result *res, int helm)
{
	size_t n = res->nspiral, ilo = 0, ihi = 0;
	int found_lo = 0, found_hi = 0;
	/* the folds nearest to straight running: spurious extremes far out in
	 * r' (where the model leaves its range) are not the loop */
	for (size_t i = 1; i + 1 < n; i++) {
		double a0 = helm * res->spiral[i - 1].delta, a = helm * res->spiral[i].delta;
		double a1 = helm * res->spiral[i + 1].delta, rp = fabs(res->spiral[i].rp);
		if (a >= a0 && a > a1 && (!found_lo || rp < fabs(res->spiral[ilo].rp))) {
			ilo = i;
			found_lo = 1;
		}
		if (a <= a0 && a < a1 && (!found_hi || rp < fabs(res->spiral[ihi].rp))) {
			ihi = i;
			found_hi = 1;
		}
	}
	if (found_lo && found_hi && res->spiral[ilo].rp >= res->spiral[ihi].rp)
		found_lo = found_hi = 0;
	if (!found_lo || !found_hi) {
		sim_measure(res, "loop width", 0.0, "deg");
		sim_measure(res, "loop height", 0.0, "-");
		return;
	}
	double alo = helm * res->spiral[ilo].delta, ahi = helm * res->spiral[ihi].delta;
	double ac = 0.5 * (alo + ahi);
	double up = branch_rp(res, helm, ihi, n, ac), low = branch_rp(res, helm, 0, ilo + 1, ac);
	sim_measure(res, "loop width", (alo - ahi) / SIM_DEG, "deg");
	sim_measure(res, "loop height", up - low, "-");
	sim_measure(res, "fold r' low", res->spiral[ilo].rp, "-");
	sim_measure(res, "fold r' high", res->spiral[ihi].rp, "-");
}

/* Continues the steady states from x0 in steps of r'; stops (without
 * error) where no steady state is found any more, the largest r' reached
 * going to *reached. */
static int sweep(steady_ctx *c, const pmm_sim_ship_info *in, const double x0[3], double step, int n,
		 pmm_sim_result *res, double *reached)
{
	double x[3] = { x0[0], x0[1], x0[2] };
	*reached = 0.0;
	for (int i = 1; i <= n; i++) {
		c->rp = i * step;
		if (newton(c, x) || !(x[0] > 0.05 * x0[0]))
			return PMM_OK;
		int st = add_steady(c, in, x, res);
		if (st)
			return st;
		*reached = c->rp;
	}
	return PMM_OK;
}

int sim_reverse_spiral(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		       const pmm_sim_manoeuvre *m, pmm_sim_result *res)
{
	double step = m->spiral_step, rmax = m->spiral_max;
	if (!(step > 0.0) || !(rmax > 0.0) || rmax / step > 5000)
		return sim_fail(res, PMM_ERANGE, "reverse spiral: bad r' range or step");
	steady_ctx c = { 0 };
	c.e.ahead = s->ahead;
	c.e.U0 = 1.0;
	c.e.L = 1.0;
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		c.e.mass[i] = s->info.mass[i];
	c.e.paper_rigid = cfg->paper_rigid_body;
	c.rate = isnan(m->rate) ? m->speed : m->rate;
	double x[3] = { m->speed, 0.0, 0.0 };
	c.rp = 0.0;
	if (newton(&c, x))
		return sim_fail(res, PMM_EFAILED, "reverse spiral: no straight-running equilibrium");
	int n = (int)floor(rmax / step + 1e-9);
	int st = add_steady(&c, &s->info, x, res);
	double up = 0.0, down = 0.0;
	if (!st)
		st = sweep(&c, &s->info, x, step, n, res, &up);
	if (!st)
		st = sweep(&c, &s->info, x, -step, n, res, &down);
	/* where the steady states end (speed collapse, no equilibrium) */
	sim_measure(res, "largest steady r' starboard", up, "-");
	sim_measure(res, "largest steady r' port", -down, "-");
	double lam = cfg->full_scale ? s->info.scale : 1.0;
	for (size_t i = 0; i < res->nspiral; i++) /* speeds: U/U0 -> m/s */
		res->spiral[i].U *= s->info.U0 * sqrt(lam);
	qsort(res->spiral, res->nspiral, sizeof *res->spiral, cmp_rp);
	res->full_scale = cfg->full_scale;
	res->L = s->info.lpp * lam;
	res->U_app = m->speed * s->info.U0 * sqrt(lam);
	res->scale = lam;
	if (!st)
		reverse_loop(res, s->info.helm);
	res->status = st;
	return st;
}
