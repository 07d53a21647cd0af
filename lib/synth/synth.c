/* The virtual PMM: the mechanism's motion for each test mode, the model's
 * forces on it, and the dynamometer's log with seeded noise.
 *
 * Everything is analytic: the sway strut and yaw drive follow closed-form
 * signals (a raised-cosine start-up ramp times a sinusoid), differentiated
 * exactly up to the third derivative that the tangent-heading yaw rate
 * acceleration needs; the forces are the model's quasi-steady expansion at the
 * exact ship-axis state. So a noise-free log is the model's answer to rounding,
 * which is what lets the analysis be tested to near machine precision. The
 * noise generator (xoshiro256** seeded through splitmix64, Gaussian by
 * Marsaglia's polar method) is implemented here, not taken from a library, so
 * that a seed gives the same numbers everywhere. */
#include "xoshiro.h"
#include <pmm/synth.h>

#include <math.h>
#include <string.h>

/* ---- signals ---- */

/* The start-up ramp R(t) and its first three derivatives. */
static void ramp_at(double Tr, double t, double R[4])
{
	if (!(Tr > 0) || t >= Tr) {
		R[0] = 1.0;
		R[1] = R[2] = R[3] = 0.0;
		return;
	}
	if (t <= 0) {
		R[0] = R[1] = R[2] = R[3] = 0.0;
		return;
	}
	double a = M_PI / Tr, s = sin(a * t), c = cos(a * t);
	R[0] = 0.5 * (1.0 - c);
	R[1] = 0.5 * a * s;
	R[2] = 0.5 * a * a * c;
	R[3] = -0.5 * a * a * a * s;
}

/* x(t) = R(t) A f(w t + ph), f = sin (or cos when use_cos), with its first
 * three derivatives by Leibniz' rule. */
static void oscillation(const double R[4], double A, double w, double t, double ph, int use_cos,
			double x[4])
{
	double s = sin(w * t + ph), c = cos(w * t + ph);
	double g[4];
	if (use_cos) {
		g[0] = A * c;
		g[1] = -A * w * s;
		g[2] = -A * w * w * c;
		g[3] = A * w * w * w * s;
	} else {
		g[0] = A * s;
		g[1] = A * w * c;
		g[2] = -A * w * w * s;
		g[3] = -A * w * w * w * c;
	}
	x[0] = R[0] * g[0];
	x[1] = R[1] * g[0] + R[0] * g[1];
	x[2] = R[2] * g[0] + 2.0 * R[1] * g[1] + R[0] * g[2];
	x[3] = R[3] * g[0] + 3.0 * R[2] * g[1] + 3.0 * R[1] * g[2] + R[0] * g[3];
}

static int motion_ok(const pmm_synth_motion *m)
{
	if (!m || !pmm_mode_name(m->mode) || !(m->speed > 0) || !isfinite(m->speed))
		return 0;
	if (pmm_mode_is_dynamic(m->mode) && !(m->omega > 0 && isfinite(m->omega)))
		return 0;
	if (!isfinite(m->yaw_rate))
		return 0;
	return m->ramp >= 0 && isfinite(m->ramp);
}

/* The heading tangent to the path plus the drift: psi = beta + atan(z),
 * z = y0'/U, and its first two derivatives. */
static void tangent_heading(double beta, double U, const double y[4], double psi[3])
{
	double z = y[1] / U, z1 = y[2] / U, z2 = y[3] / U, g = 1.0 / (1.0 + z * z);
	psi[0] = beta + atan(z);
	psi[1] = z1 * g;
	psi[2] = z2 * g - 2.0 * z * z1 * z1 * g * g;
}

int pmm_synth_mechanism_at(const pmm_synth_motion *m, double t, pmm_synth_mech *out)
{
	if (!motion_ok(m) || !out || !isfinite(t))
		return PMM_EINVAL;
	double R[4], y[4] = {0, 0, 0, 0}, psi[3] = {m->drift, 0, 0}, x[4] = {0, 0, 0, 0};
	ramp_at(m->ramp, t, R);
	const double w = m->omega;
	/* the motion the mode's mechanism imposes (pmm/mode.h) */
	const unsigned mo = pmm_mode_motion(m->mode);
	if ((mo & PMM_MOTION_SWAY) && (mo & PMM_MOTION_YAW)) {
		/* combined: strut sway and a yaw drive of their own, phase apart */
		double p[4];
		oscillation(R, m->sway_amplitude, w, t, m->phase, 0, y);
		oscillation(R, m->yaw_amplitude, w, t, 0.0, 1, p);
		psi[0] = m->drift + p[0];
		psi[1] = p[1];
		psi[2] = p[2];
	} else if (mo & PMM_MOTION_YAW) {
		/* yaw: the strut's sway, the heading tangent to the path */
		oscillation(R, m->sway_amplitude, w, t, 0.0, 0, y);
		tangent_heading(m->drift, m->speed, y, psi);
	} else if (mo & PMM_MOTION_SWAY) {
		oscillation(R, m->sway_amplitude, w, t, 0.0, 0, y);
	} else if (mo & PMM_MOTION_SURGE) {
		oscillation(R, m->surge_amplitude, w, t, 0.0, 0, x);
	}
	/* a rotating arm: the path turns with the model (pmm/kinematics.h:
	 * yaw_rate_const), u and v stay, r is the arm's */
	const pmm_mode_desc *md = pmm_mode_find(m->mode);
	const double turn = md && md->varied == PMM_VARIED_YAW_RATE ? m->yaw_rate : 0.0;
	const double U = m->speed + x[1], Ud = x[2];
	const double c = cos(psi[0]), s = sin(psi[0]), r = psi[1];
	out->U = U;
	out->Ud = Ud;
	out->y0 = y[0];
	out->y0d = y[1];
	out->psi = psi[0];
	out->kin.psi = psi[0];
	out->kin.u = U * c + y[1] * s;
	out->kin.v = -U * s + y[1] * c;
	out->kin.r = turn != 0 ? r + turn : r;
	out->kin.ud = Ud * c - U * s * r + y[2] * s + y[1] * c * r;
	out->kin.vd = -Ud * s - U * c * r + y[2] * c - y[1] * s * r;
	out->kin.rd = psi[2];
	return PMM_OK;
}

void pmm_synth_state(const pmm_synth_motion *m, const pmm_synth_mech *k, double lpp, double U0,
		     pmm_state *s)
{
	const double U = m->speed, L = lpp;
	s->u = (k->kin.u - U0) / U0;
	s->v = k->kin.v / U;
	s->r = k->kin.r * L / U;
	s->d = m->rudder;
	s->n = m->eta;
	s->ud = k->kin.ud * L / (U * U);
	s->vd = k->kin.vd * L / (U * U);
	s->rd = k->kin.rd * L * L / (U * U);
}

void pmm_synth_ship_complete(pmm_ship *ship)
{
	if (!ship || ship->iz > 0)
		return;
	ship->iz = ship->mass * (ship->kzz * ship->kzz + ship->xg * ship->xg);
}

static int setup_ok(const pmm_synth_setup *s)
{
	return s && s->model && s->ship.lpp > 0 && s->ship.rho > 0 && s->ship.mass > 0 &&
	       s->U0 > 0 && isfinite(s->U0) && s->prop_rate >= 0;
}

int pmm_synth_sample_at(const pmm_synth_setup *s, const pmm_synth_motion *m, double t,
			double ch[PMM_CH_COUNT])
{
	if (!setup_ok(s) || !ch)
		return PMM_EINVAL;
	pmm_synth_mech k;
	int st = pmm_synth_mechanism_at(m, t, &k);
	if (st != PMM_OK)
		return st;
	pmm_state ps;
	pmm_synth_state(m, &k, s->ship.lpp, s->U0, &ps);
	double f[PMM_EQ_COUNT];
	pmm_model_eval(s->model, &ps, f);
	const double L = s->ship.lpp, q = 0.5 * s->ship.rho * m->speed * m->speed;
	double X = f[PMM_EQ_X] * q * L * L, Y = f[PMM_EQ_Y] * q * L * L, N = f[PMM_EQ_N] * q * L * L * L;
	if (s->include_inertia) {
		double xr, yr, nr;
		pmm_kinematics_rigid_body(&s->ship, &k.kin, &xr, &yr, &nr);
		X -= xr;
		Y -= yr;
		N -= nr;
	}
	ch[PMM_CH_TIME] = t;
	ch[PMM_CH_SPEED] = k.U;
	ch[PMM_CH_SWAY] = k.y0;
	ch[PMM_CH_SWAY_VEL] = k.y0d;
	ch[PMM_CH_YAW] = k.psi;
	ch[PMM_CH_YAW_RATE] = k.kin.r;
	ch[PMM_CH_RUDDER] = m->rudder;
	/* eta = (n/n0)(U0/u) held at the run's value: n follows the surge speed */
	ch[PMM_CH_PROPELLER] = m->eta * s->prop_rate * k.kin.u / s->U0;
	ch[PMM_CH_ETA] = m->eta;
	ch[PMM_CH_X] = X;
	ch[PMM_CH_Y] = Y;
	ch[PMM_CH_N] = N;
	return PMM_OK;
}

/* ---- noise ---- */

typedef struct rng {
	uint64_t s[4];
	int has_spare;
	double spare;
} rng;

static void rng_seed(rng *g, uint64_t seed)
{
	for (int i = 0; i < 4; i++)
		g->s[i] = pmm_splitmix64(&seed);
	g->has_spare = 0;
	g->spare = 0.0;
}

/* An output as a uniform in (-1, 1): 53 random bits, centred. */
static double rng_sym(uint64_t x)
{
	return ((double)(x >> 11) + 0.5) * (2.0 / 9007199254740992.0) - 1.0;
}

/* A standard normal deviate (polar method, pmm_xoshiro_polar). */
static double rng_gauss(rng *g)
{
	return pmm_xoshiro_polar(g->s, rng_sym, &g->has_spare, &g->spare);
}

uint64_t pmm_synth_run_seed(uint64_t plan_seed, const char *run_id)
{
	uint64_t h = 0xcbf29ce484222325ull; /* FNV-1a of the id */
	for (const char *p = run_id ? run_id : ""; *p; p++)
		h = (h ^ (unsigned char)*p) * 0x100000001b3ull;
	uint64_t x = plan_seed ^ pmm_rotl64(h, 32);
	return pmm_splitmix64(&x) ^ h;
}

int pmm_synth_run(const pmm_synth_setup *s, const pmm_synth_motion *m, double rate, size_t n,
		  uint64_t seed, double *const ch[PMM_CH_COUNT])
{
	if (!setup_ok(s) || !motion_ok(m) || !ch || !(rate > 0) || !isfinite(rate))
		return PMM_EINVAL;
	/* one stream per channel: a channel's noise does not depend on which
	 * other channels are noisy */
	rng g[PMM_CH_COUNT];
	for (int c = 0; c < PMM_CH_COUNT; c++)
		rng_seed(&g[c], seed + 0x632be59bd9b4e019ull * (uint64_t)(c + 1));
	double x[PMM_CH_COUNT];
	for (size_t i = 0; i < n; i++) {
		int st = pmm_synth_sample_at(s, m, (double)i / rate, x);
		if (st != PMM_OK)
			return st;
		for (int c = 0; c < PMM_CH_COUNT; c++) {
			if (c != PMM_CH_TIME) {
				x[c] += s->offset[c];
				if (s->noise[c] > 0)
					x[c] += s->noise[c] * rng_gauss(&g[c]);
			}
			if (ch[c])
				ch[c][i] = x[c];
		}
	}
	return PMM_OK;
}
