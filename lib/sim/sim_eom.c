/* The equations of motion: surge, sway and yaw of equation (5) in the prime
 * system with the instantaneous speed U = sqrt(u^2 + v^2), the hydrodynamic
 * forces and added-mass matrix from the compiled model, the rigid-body terms
 * from the mass properties, and the kinematics of the earth-fixed track.
 * Also the ship object (compiled ahead model, astern overlay, ship data) and
 * the linear derivatives with the stability criterion. docs/simulation.md
 * writes the equations out; the right-hand side allocates nothing. */
#include "sim_private.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

double sim_ramp_value(const sim_ramp *r, double t)
{
	double dt = t - r->t0;
	if (dt <= 0.0)
		return r->v0;
	double span = r->v1 - r->v0, move = r->rate * dt;
	if (move >= fabs(span))
		return r->v1;
	return r->v0 + (span > 0 ? move : -move);
}

double sim_ramp_end(const sim_ramp *r)
{
	if (r->v1 == r->v0 || isinf(r->rate))
		return r->t0;
	return r->t0 + fabs(r->v1 - r->v0) / r->rate;
}

void sim_eom_prime(const sim_eom *e, double t, const double y[], pmm_state *s)
{
	double u = y[S_U], v = y[S_V];
	double U = fmax(sqrt(u * u + v * v), e->u_floor);
	s->u = (u - e->U0) / e->U0;
	s->v = v / U;
	s->r = y[S_R] * e->L / U;
	s->d = sim_ramp_value(&e->rudder, t);
	/* eta = (n/n0)(U0/u): the propeller rate ratio times the speed ratio. */
	s->n = sim_ramp_value(&e->engine, t) * e->U0 / fmax(u, e->u_eta);
	s->ud = s->vd = s->rd = 0.0;
}

/* The inverse of the 3 x 3 mass matrix by its adjugate. Returns -1 when it
 * is singular. */
static int invert3(const double M[3][3], double inv[3][3])
{
	double c[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
			c[i][j] = M[i1][j1] * M[i2][j2] - M[i1][j2] * M[i2][j1];
		}
	double det = M[0][0] * c[0][0] + M[0][1] * c[0][1] + M[0][2] * c[0][2];
	if (!(fabs(det) > 0.0) || !isfinite(det))
		return -1;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			inv[i][j] = c[j][i] / det;
	return 0;
}

/* M^-1 for the added-mass matrix a, from the cache when a is the one seen
 * last (always, for added-mass coefficients that do not depend on the
 * state). */
static const double (*mass_inverse(const sim_eom *e, const double a[3][3]))[3]
{
	struct sim_minv *c = (struct sim_minv *)&e->minv; /* a cache, not state */
	if (c->valid && memcmp(c->a, a, sizeof c->a) == 0)
		return c->inv;
	double m = e->mass[PMM_MASS_M], Iz = e->mass[PMM_MASS_IZ], xg = e->mass[PMM_MASS_XG];
	double M[3][3] = {
		{ m - a[0][0], -a[0][1], -a[0][2] },
		{ -a[1][0], m - a[1][1], m * xg - a[1][2] },
		{ -a[2][0], m * xg - a[2][1], Iz - a[2][2] },
	};
	c->valid = 0;
	if (invert3(M, c->inv) != 0)
		return NULL;
	memcpy(c->a, a, sizeof c->a);
	c->valid = 1;
	return c->inv;
}

int sim_eom_solve(const sim_eom *e, const pmm_state *s, double uU,
			 double acc[3])
{
	const pmm_model_compiled *c =
		(s->n < 0.0 && e->astern) ? e->astern : e->ahead;
	double f[3], a[3][3];
	pmm_model_eval_split(c, s, f, a);
	double m = e->mass[PMM_MASS_M], xg = e->mass[PMM_MASS_XG];
	if (e->paper_rigid)
		uU = 1.0;
	double b[3] = {
		f[0] + m * (s->v * s->r + xg * s->r * s->r),
		f[1] - m * uU * s->r,
		f[2] - m * xg * uU * s->r,
	};
	const double (*inv)[3] = mass_inverse(e, a);
	if (!inv)
		return -1;
	for (int i = 0; i < 3; i++)
		acc[i] = inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2];
	return 0;
}

int sim_eom_rhs(double t, const double y[], double dydt[], void *params)
{
	sim_eom *e = params;
	e->nrhs++;
	double u = y[S_U], v = y[S_V], r = y[S_R];
	double U = sqrt(u * u + v * v), Ue = fmax(U, e->u_floor);
	pmm_state s;
	sim_eom_prime(e, t, y, &s);
	double acc[3];
	if (sim_eom_solve(e, &s, u / Ue, acc) != 0)
		return GSL_EBADFUNC;
	double k = Ue * Ue / e->L;
	double cp = cos(y[S_PSI]), sp = sin(y[S_PSI]);
	dydt[S_X] = u * cp - v * sp;
	dydt[S_Y] = u * sp + v * cp;
	dydt[S_PSI] = r;
	dydt[S_U] = k * acc[0];
	dydt[S_V] = k * acc[1];
	dydt[S_R] = k * acc[2] / e->L;
	dydt[S_S] = U;
	if (!isfinite(dydt[S_U]) || !isfinite(dydt[S_V]) || !isfinite(dydt[S_R]))
		return GSL_EBADFUNC;
	return GSL_SUCCESS;
}
