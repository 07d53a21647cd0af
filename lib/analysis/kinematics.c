/* Ship-axis kinematics from the mechanism's fitted motion, and the model's
 * rigid-body forces. Differentiating the fitted Fourier series, not the raw
 * samples, gives smooth accelerations: the raw position log differentiated
 * twice would turn sensor noise into large acceleration noise and, through
 * the inertia terms, into the forces. */
#include <pmm/kinematics.h>

#include <math.h>

static void signal_at(int has, const pmm_fourier *f, double c, double t, double *x, double *d,
		      double *dd)
{
	if (has) {
		pmm_harmonics_eval(f, t, x, d, dd);
	} else {
		*x = c;
		*d = 0.0;
		*dd = 0.0;
	}
}

/* A Fourier series and its two derivatives at the phase (c1, s1). */
static void series_at_phase(int has, const pmm_fourier *f, double cst, double c1, double s1, double *x,
			    double *d, double *dd)
{
	if (has) {
		pmm_harmonics_eval_phase(f, c1, s1, x, d, dd);
	} else {
		*x = cst;
		*d = *dd = 0.0;
	}
}

static void ship_axes(double y, double yd, double ydd, double psi, double psid, double psidd, double U,
		      double Ud, pmm_kin *k);

void pmm_kinematics_state(const pmm_motion *m, double t, double U, double lpp, double delta, double eta,
			  pmm_state *s)
{
	pmm_kin k;
	pmm_kinematics_at(m, t, &k);
	const double L = lpp;
	s->u = k.u / U - 1.0;
	s->v = k.v / U;
	s->r = k.r * L / U;
	s->ud = k.ud * L / (U * U);
	s->vd = k.vd * L / (U * U);
	s->rd = k.rd * L * L / (U * U);
	s->d = delta;
	s->n = eta;
}

void pmm_kinematics_at_phase(const pmm_motion *m, double c1, double s1, pmm_kin *k)
{
	double y, yd, ydd, psi, psid, psidd, U, Ud, Udd;
	series_at_phase(m->has_sway, &m->sway, m->sway_const, c1, s1, &y, &yd, &ydd);
	series_at_phase(m->has_yaw, &m->yaw, m->yaw_const, c1, s1, &psi, &psid, &psidd);
	series_at_phase(m->has_speed, &m->speed, m->speed_const, c1, s1, &U, &Ud, &Udd);
	ship_axes(y, yd, ydd, psi, psid, psidd, U, Ud, k);
	if (m->yaw_rate_const != 0)
		k->r += m->yaw_rate_const;
}

void pmm_kinematics_at(const pmm_motion *m, double t, pmm_kin *k)
{
	double y, yd, ydd, psi, psid, psidd, U, Ud, Udd;
	signal_at(m->has_sway, &m->sway, m->sway_const, t, &y, &yd, &ydd);
	signal_at(m->has_yaw, &m->yaw, m->yaw_const, t, &psi, &psid, &psidd);
	signal_at(m->has_speed, &m->speed, m->speed_const, t, &U, &Ud, &Udd);
	ship_axes(y, yd, ydd, psi, psid, psidd, U, Ud, k);
	/* a steady turn: the path turns with the model, so u and v (above, in
	 * the turning frame) stay as they are and only r grows */
	if (m->yaw_rate_const != 0)
		k->r += m->yaw_rate_const;
}

/* Earth-fixed motion to ship axes (pmm/kinematics.h). */
static void ship_axes(double y, double yd, double ydd, double psi, double psid, double psidd, double U,
		      double Ud, pmm_kin *k)
{
	double c = cos(psi), s = sin(psi);
	k->psi = psi;
	k->u = U * c + yd * s;
	k->v = -U * s + yd * c;
	k->r = psid;
	k->ud = Ud * c - U * s * psid + ydd * s + yd * c * psid;
	k->vd = -Ud * s - U * c * psid + ydd * c - yd * s * psid;
	k->rd = psidd;
}

void pmm_kinematics_rigid_body(const pmm_ship *ship, const pmm_kin *k, double *x, double *y, double *n)
{
	const double m = ship->mass, xg = ship->xg;
	*x = m * (k->ud - k->v * k->r - xg * k->r * k->r);
	*y = m * (k->vd + k->u * k->r + xg * k->rd);
	*n = ship->iz * k->rd + m * xg * (k->vd + k->u * k->r);
}

void pmm_kinematics_integrate(const pmm_fourier *vel, pmm_fourier *pos, double *drift)
{
	*pos = *vel;
	*drift = vel->c0;
	pos->c0 = 0.0;
	pos->se_c0 = 0.0;
	/* integral of a cos(kwt) + b sin(kwt) is (a sin(kwt) - b cos(kwt)) / (kw) */
	for (int k = 1; k <= vel->K; k++) {
		double kw = k * vel->omega;
		pos->a[k] = -vel->b[k] / kw;
		pos->b[k] = vel->a[k] / kw;
		pos->se_a[k] = vel->se_b[k] / kw;
		pos->se_b[k] = vel->se_a[k] / kw;
	}
}
