/* The integrator wrapper: GSL odeiv2 (evolve + scaled error control) over
 * the equations of motion, with the rudder and engine orders as ramps whose
 * ends are breakpoints of the integration (so the right-hand side is smooth
 * within every step), events located on their crossing by Illinois regula
 * falsi on exact re-steps from the start of the step that crossed, the
 * divergence checks after every step, and the time-history recording. */
#include "grow.h"
#include "sim_private.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sim_fail(pmm_sim_result *r, int code, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(r->message, sizeof r->message, fmt, ap);
	va_end(ap);
	r->status = code;
	return code;
}

static const gsl_odeiv2_step_type *stepper_type(int which)
{
	switch (which) {
	case PMM_SIM_RKF45: return gsl_odeiv2_step_rkf45;
	case PMM_SIM_RKCK: return gsl_odeiv2_step_rkck;
	default: return gsl_odeiv2_step_rk8pd;
	}
}

static void setup_eom(sim_run *R, const pmm_sim_ship *s, double lam,
		      double speed)
{
	const pmm_sim_ship_info *in = &s->info;
	sim_eom *e = &R->eom;
	e->ahead = s->ahead;
	e->astern = s->astern;
	e->L = in->lpp * lam;
	e->U0 = in->U0 * sqrt(lam);
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		e->mass[i] = in->mass[i];
	e->u_floor = 1e-6 * e->U0;
	e->paper_rigid = R->cfg->paper_rigid_body;
	/* Froude scaling: times go as sqrt(length), so a model-scale run
	 * turns the rudder sqrt(scale / lam) times faster than full scale. */
	double tfac = sqrt(in->scale / lam);
	R->rudder_rate = R->cfg->rudder_rate * SIM_DEG * tfac;
	R->engine_time = R->cfg->engine_time / tfac;
	e->rudder = (sim_ramp){ 0.0, 0.0, 0.0, R->rudder_rate };
	e->engine = (sim_ramp){ 0.0, speed, speed, INFINITY };
	R->U_app = speed * e->U0;
	R->t_unit = e->L / R->U_app;
	e->u_eta = 0.25 * R->cfg->stop_speed * R->U_app;
}

static void setup_scales(sim_run *R)
{
	double L = R->eom.L, U = R->U_app;
	R->scale_abs[S_X] = R->scale_abs[S_Y] = R->scale_abs[S_S] = L;
	R->scale_abs[S_PSI] = 1.0;
	R->scale_abs[S_U] = R->scale_abs[S_V] = U;
	R->scale_abs[S_R] = U / L;
}

int sim_run_init(sim_run *R, const pmm_sim_ship *s, const pmm_sim_config *cfg,
		 double speed, pmm_sim_result *res)
{
	memset(R, 0, sizeof *R);
	R->cfg = cfg;
	R->res = res;
	double lam = cfg->full_scale ? s->info.scale : 1.0;
	setup_eom(R, s, lam, speed);
	setup_scales(R);
	R->helm = s->info.helm;
	res->full_scale = cfg->full_scale;
	res->L = R->eom.L;
	res->U_app = R->U_app;
	res->scale = lam;
	R->sys = (gsl_odeiv2_system){ sim_eom_rhs, NULL, S_DIM, &R->eom };
	pmm_error_gsl_quiet();
	R->step = gsl_odeiv2_step_alloc(stepper_type(cfg->stepper), S_DIM);
	R->ctl = gsl_odeiv2_control_scaled_new(cfg->rtol, cfg->rtol, 1.0, 0.0,
					       R->scale_abs, S_DIM);
	R->evo = gsl_odeiv2_evolve_alloc(S_DIM);
	if (!R->step || !R->ctl || !R->evo) {
		sim_run_free(R);
		return PMM_ENOMEM;
	}
	R->y[S_U] = R->U_app;
	R->h = 0.05 * R->t_unit;
	R->max_steps = 2000000;
	R->t_rec = 0.0;
	return PMM_OK;
}

void sim_run_free(sim_run *R)
{
	if (R->evo)
		gsl_odeiv2_evolve_free(R->evo);
	if (R->ctl)
		gsl_odeiv2_control_free(R->ctl);
	if (R->step)
		gsl_odeiv2_step_free(R->step);
	R->evo = NULL;
	R->ctl = NULL;
	R->step = NULL;
}

void sim_run_sample(const sim_run *R, pmm_sim_sample *s)
{
	const double *y = R->y;
	const sim_eom *e = &R->eom;
	s->t = R->t;
	s->x = y[S_X];
	s->y = y[S_Y];
	s->psi = y[S_PSI];
	s->u = y[S_U];
	s->v = y[S_V];
	s->r = y[S_R];
	s->delta = sim_ramp_value(&e->rudder, R->t);
	s->eta = sim_ramp_value(&e->engine, R->t) * e->U0 / fmax(y[S_U], e->u_eta);
	s->U = hypot(y[S_U], y[S_V]);
	s->beta = atan2(-y[S_V], y[S_U]);
	s->rp = y[S_R] * e->L / fmax(s->U, e->u_floor);
}

static int record(sim_run *R)
{
	pmm_sim_result *r = R->res;
	pmm_sim_sample *s = pmm_grow(r->sample, r->nsample, &r->cap_sample_, sizeof *s, 256);
	if (!s)
		return sim_fail(r, PMM_ENOMEM, "out of memory for the time history");
	r->sample = s;
	sim_run_sample(R, &r->sample[r->nsample++]);
	return PMM_OK;
}

int sim_run_mark(sim_run *R, int kind)
{
	pmm_sim_result *r = R->res;
	pmm_sim_event *e = pmm_grow(r->event, r->nevent, &r->cap_event_, sizeof *e, 256);
	if (!e)
		return sim_fail(r, PMM_ENOMEM, "out of memory for the events");
	r->event = e;
	pmm_sim_event *ev = &r->event[r->nevent++];
	ev->kind = kind;
	sim_run_sample(R, &ev->at);
	if (R->cfg->record_dt != 0.0)
		return record(R);
	return PMM_OK;
}

void sim_run_rudder(sim_run *R, double delta)
{
	double now = sim_ramp_value(&R->eom.rudder, R->t);
	R->eom.rudder = (sim_ramp){ R->t, now, delta, R->rudder_rate };
	sim_run_mark(R, PMM_SIM_EV_ORDER);
}

void sim_run_engine(sim_run *R, double rate)
{
	double now = sim_ramp_value(&R->eom.engine, R->t);
	double speed = R->engine_time > 0.0 ? 1.0 / R->engine_time : INFINITY;
	R->eom.engine = (sim_ramp){ R->t, now, rate, speed };
	sim_run_mark(R, PMM_SIM_EV_ORDER);
}

void sim_calm_reset(sim_calm *c)
{
	c->last[0] = c->last[1] = c->last[2] = NAN;
	c->n = 0;
}

int sim_calm_update(sim_calm *c, const sim_run *R)
{
	pmm_sim_sample s;
	sim_run_sample(R, &s);
	double now[3] = { s.U / R->U_app, s.v / fmax(s.U, R->eom.u_floor), s.rp };
	double d = fmax(fabs(now[0] - c->last[0]), fmax(fabs(now[1] - c->last[1]), fabs(now[2] - c->last[2])));
	c->n = d < SIM_STEADY_RATE ? c->n + 1 : 0;
	memcpy(c->last, now, sizeof c->last);
	return c->n >= SIM_STEADY_WINDOW;
}

void sim_run_deriv(sim_run *R, double dydt[S_DIM])
{
	sim_eom_rhs(R->t, R->y, dydt, &R->eom);
}

static double event_value(sim_run *R, const sim_event *e, double t,
			  const double *y)
{
	double d[S_DIM];
	switch (e->kind) {
	case EV_HEADING: return y[S_PSI] - e->level;
	case EV_YAWRATE: return y[S_R] - e->level;
	case EV_SURGE: return y[S_U] - e->level;
	case EV_SPEED: return hypot(y[S_U], y[S_V]) - e->level;
	default:
		sim_eom_rhs(t, y, d, &R->eom);
		return d[S_R] - e->level;
	}
}

/* 1 if g has passed to the far side of the crossing that starts at g0. */
static int passed(double g0, double g)
{
	return g0 < 0.0 ? g >= 0.0 : g <= 0.0;
}

static int crossed(const sim_event *e, double g0, double g1)
{
	if (e->dir >= 0 && g0 < 0.0 && g1 >= 0.0)
		return 1;
	return e->dir <= 0 && g0 > 0.0 && g1 <= 0.0;
}

int sim_run_restep(sim_run *R, double t0, const double *y0, double c, double *y)
{
	double yerr[S_DIM];
	memcpy(y, y0, sizeof(double) * S_DIM);
	gsl_odeiv2_step_reset(R->step);
	int st = gsl_odeiv2_step_apply(R->step, t0, c, y, yerr, NULL, NULL, &R->sys);
	gsl_odeiv2_step_reset(R->step);
	return st == GSL_SUCCESS ? 0 : -1;
}

int sim_run_falsi(sim_run *R, sim_gfun g, const void *ctx, double t0, const double *y0, double H,
		  double g0, double g1, double tol, double *off, double *ybest)
{
	double a = 0.0, b = H, ga = g0, gb = g1;
	double ytmp[S_DIM];
	memcpy(ybest, R->y, sizeof ytmp);
	int side = 0;
	for (int it = 0; it < 60 && b - a > 1e-10 * H; it++) {
		double c = (a * gb - b * ga) / (gb - ga);
		if (!(c > a && c < b))
			c = 0.5 * (a + b);
		if (sim_run_restep(R, t0, y0, c, ytmp)) {
			*off = c;
			return -1;
		}
		double gc = g(R, ctx, t0 + c, ytmp);
		int past = passed(g0, gc);
		if (past) {
			b = c;
			gb = gc;
			memcpy(ybest, ytmp, sizeof ytmp);
			if (side == 1)
				ga *= 0.5;
			side = 1;
		} else {
			a = c;
			ga = gc;
			if (side == -1)
				gb *= 0.5;
			side = -1;
		}
		/* done when just past the crossing by the margin asked for */
		if (past && fabs(gc) <= tol)
			break;
	}
	*off = b;
	return 0;
}

static double event_g(sim_run *R, const void *ctx, double t, const double *y)
{
	return event_value(R, ctx, t, y);
}

/* Finds the crossing inside the step (t0, y0) -> (t0 + H, R->y) and moves
 * the run there (the state just past the crossing, by a rounding-level
 * margin). */
static int locate(sim_run *R, const sim_event *e, double t0, const double *y0,
		  double H, double g0, double g1)
{
	double ybest[S_DIM], b;
	if (sim_run_falsi(R, event_g, e, t0, y0, H, g0, g1, 1e-13 * (fabs(g0) + fabs(g1)), &b, ybest))
		return sim_fail(R->res, PMM_EDIVERGE,
				"non-finite state while locating an event at t = %.6g s", t0 + b);
	R->t = t0 + b;
	memcpy(R->y, ybest, sizeof ybest);
	gsl_odeiv2_step_reset(R->step);
	gsl_odeiv2_evolve_reset(R->evo);
	return PMM_OK;
}

static int check_state(sim_run *R)
{
	const double *y = R->y;
	for (int i = 0; i < S_DIM; i++)
		if (!isfinite(y[i]))
			return sim_fail(R->res, PMM_EDIVERGE,
					"the state became non-finite at t = %.6g s", R->t);
	double U = hypot(y[S_U], y[S_V]);
	double rp = fabs(y[S_R]) * R->eom.L / fmax(U, R->U_app);
	if (rp > R->cfg->r_max)
		return sim_fail(R->res, PMM_EDIVERGE,
				"the yaw rate ran away: |r| L/U = %.3g > %.3g at t = %.6g s "
				"(heading change %.1f deg, speed %.3g m/s)",
				rp, R->cfg->r_max, R->t, y[S_PSI] / SIM_DEG, U);
	/* the reference speed: the approach, or the model's U0 when the
	 * manoeuvre starts slower (accelerating turn) */
	if (U > R->cfg->speed_max * fmax(R->U_app, R->eom.U0))
		return sim_fail(R->res, PMM_EDIVERGE,
				"the speed ran away: U = %.4g m/s > %.3g x the reference speed at t = %.6g s",
				U, R->cfg->speed_max, R->t);
	return PMM_OK;
}

/* A ship whose surge speed falls far below the approach speed has left
 * the model's range (eta = (n/n0)(U0/u) grows without bound): the run
 * stops there. Manoeuvres that end on a low speed (stop, coast) meet their
 * own event at stop_speed first. */
static int check_slow(sim_run *R)
{
	double lim = 0.5 * R->cfg->stop_speed * R->U_app;
	if (R->y[S_U] >= lim)
		return PMM_OK;
	return sim_fail(R->res, PMM_EDIVERGE,
			"the speed collapsed: u = %.3g m/s < %.3g x the approach speed at t = %.6g s "
			"(heading change %.1f deg); the model is not valid so far from its approach "
			"speed (eta = %.3g)",
			R->y[S_U], 0.5 * R->cfg->stop_speed, R->t, R->y[S_PSI] / SIM_DEG,
			sim_ramp_value(&R->eom.engine, R->t) * R->eom.U0 / fmax(R->y[S_U], R->eom.u_eta));
}

/* The next time the integration must stop at: a ramp end or a recording. */
static double next_stop(const sim_run *R, double t_end)
{
	double t1 = t_end, e;
	e = sim_ramp_end(&R->eom.rudder);
	if (e > R->t && e < t1)
		t1 = e;
	e = sim_ramp_end(&R->eom.engine);
	if (e > R->t && e < t1)
		t1 = e;
	if (R->cfg->record_dt > 0.0 && R->t_rec > R->t && R->t_rec < t1)
		t1 = R->t_rec;
	return t1;
}

static int one_step(sim_run *R, double t1)
{
	double h_before = R->h;
	int st = gsl_odeiv2_evolve_apply(R->evo, R->ctl, R->step, &R->sys, &R->t,
					 t1, &R->h, R->y);
	R->res->nsteps++;
	R->res->nrejected = (long)R->evo->failed_steps;
	if (st == GSL_EBADFUNC)
		return sim_fail(R->res, PMM_EDIVERGE,
				"the equations of motion gave a non-finite value at t = %.6g s", R->t);
	if (st != GSL_SUCCESS)
		return sim_fail(R->res, PMM_EFAILED, "the integrator failed at t = %.6g s: %s",
				R->t, gsl_strerror(st));
	/* A step cut short to land on a breakpoint says nothing about the
	 * step size the solution allows. */
	if (R->t == t1 && R->h < h_before)
		R->h = h_before;
	if (!(R->h > 1e-12 * R->t_unit))
		return sim_fail(R->res, PMM_EFAILED,
				"the step size collapsed at t = %.6g s (a stiff or singular model?)", R->t);
	return check_state(R);
}

static int maybe_record(sim_run *R)
{
	double dt = R->cfg->record_dt;
	if (dt < 0.0)
		return record(R);
	if (dt > 0.0 && R->t >= R->t_rec * (1.0 - 1e-14)) {
		int st = record(R);
		while (R->t_rec <= R->t * (1.0 + 1e-14))
			R->t_rec += dt;
		return st;
	}
	return PMM_OK;
}

int sim_run_until(sim_run *R, double t_end, const sim_event *ev, int nev,
		  int *hit)
{
	double g0[8], y0[S_DIM];
	*hit = -1;
	if (nev > 8)
		return PMM_EINVAL;
	if (R->cfg->record_dt > 0.0 && R->res->nsample == 0) {
		int st = maybe_record(R);
		if (st)
			return st;
	}
	for (int k = 0; k < nev; k++)
		g0[k] = event_value(R, &ev[k], R->t, R->y);
	while (R->t < t_end) {
		if (R->res->nsteps > R->max_steps)
			return sim_fail(R->res, PMM_EFAILED, "more than %ld steps", R->max_steps);
		double t0 = R->t;
		memcpy(y0, R->y, sizeof y0);
		int st = one_step(R, next_stop(R, t_end));
		if (st)
			return st;
		int first = -1;
		double g1[8], tfirst = INFINITY;
		for (int k = 0; k < nev; k++) {
			g1[k] = event_value(R, &ev[k], R->t, R->y);
			if (!crossed(&ev[k], g0[k], g1[k]))
				continue;
			/* the earliest crossing by linear interpolation */
			double tk = g0[k] / (g0[k] - g1[k]);
			if (tk < tfirst) {
				tfirst = tk;
				first = k;
			}
		}
		if (first >= 0) {
			st = locate(R, &ev[first], t0, y0, R->t - t0, g0[first], g1[first]);
			if (st)
				return st;
			sim_range_step(R, t0, y0);
			*hit = first;
			return maybe_record(R);
		}
		sim_range_step(R, t0, y0);
		memcpy(g0, g1, sizeof(double) * (size_t)nev);
		if ((st = check_slow(R)))
			return st;
		st = maybe_record(R);
		if (st)
			return st;
	}
	return PMM_OK;
}
