/* Turning manoeuvres: the turning circle, the coasting turn (engine
 * stopped at the rudder order) and the accelerating turn (from low speed at
 * full power), with their measures: advance and transfer at 90 deg heading
 * change, tactical diameter (transfer at 180 deg), times to 90 and 180 deg,
 * and the steady (end-of-run) turning diameter, speed, yaw rate and drift
 * angle with a steadiness figure; coasting and accelerating turns add the
 * largest yaw rate and the speed at the end. Also the straight run and the
 * pull-out test, which share the "order, then wait" shape. */
#include "sim_private.h"

#include <math.h>

#define SIM_TURN_STEADY 5e-3     /* relative change of U and r over the last 90 deg */
#define SIM_TURN_STEADY_BETA 0.1 /* deg: change of the drift angle over the last 90 deg */

static double rate_of(const pmm_sim_manoeuvre *m)
{
	if (!isnan(m->rate))
		return m->rate;
	switch (m->kind) {
	case PMM_SIM_COAST: return 0.0;
	case PMM_SIM_ACCEL: return 1.0;
	case PMM_SIM_STOP: return -m->speed;
	default: return m->speed;
	}
}

static double t_limit(const sim_run *R)
{
	return R->t + R->cfg->t_max * R->t_unit;
}

/* What the turn has found so far. */
typedef struct turn_log {
	pmm_sim_sample at90, at180, atend, before_end;
	int have90, have180, haveend;
	double rmax, trmax;
	int stopped;
} turn_log;

static void turn_measures(sim_run *R, const pmm_sim_manoeuvre *m,
			  const turn_log *g)
{
	pmm_sim_result *res = R->res;
	double side = m->side;
	if (g->have90) {
		sim_measure_at(res, "advance", g->at90.x, "m", g->at90.t);
		sim_measure_at(res, "transfer", side * g->at90.y, "m", g->at90.t);
		sim_measure_at(res, "time to 90 deg", g->at90.t, "s", g->at90.t);
	}
	if (g->have180) {
		sim_measure_at(res, "tactical diameter", side * g->at180.y, "m", g->at180.t);
		sim_measure_at(res, "time to 180 deg", g->at180.t, "s", g->at180.t);
	}
	if (m->kind != PMM_SIM_TURN) {
		sim_measure_at(res, "largest yaw rate", side * g->rmax / SIM_DEG, "deg/s", g->trmax);
		sim_measure_at(res, "time of largest yaw rate", g->trmax, "s", g->trmax);
	}
	pmm_sim_sample end;
	sim_run_sample(R, &end);
	sim_measure(res, "heading change", side * end.psi / SIM_DEG, "deg");
	sim_measure(res, "time to end", end.t, "s");
	if (m->kind != PMM_SIM_TURN) {
		sim_measure(res, "final speed", end.U / PMM_SIM_KNOT, "kn");
		sim_measure(res, "final yaw rate", side * end.r / SIM_DEG, "deg/s");
		sim_measure(res, "final r'", side * end.rp, "-");
		return;
	}
	if (!g->haveend)
		return;
	/* steady (docs/simulation.md, "Steady"): over the last 90 deg of the
	 * turn the speed and the yaw rate changed by less than
	 * SIM_TURN_STEADY of their end values and the drift angle by less
	 * than SIM_TURN_STEADY_BETA; else the values are "at end" with their
	 * rates of change */
	const pmm_sim_sample *b = &g->before_end;
	double dU = fabs(end.U - b->U) / end.U, dr = fabs(end.r - b->r) / fabs(end.r);
	int steady = dU < SIM_TURN_STEADY && dr < SIM_TURN_STEADY &&
		     fabs(end.beta - b->beta) < SIM_TURN_STEADY_BETA * SIM_DEG;
	double D = 2.0 * end.U / fabs(end.r);
	sim_measure(res, steady ? "steady turning diameter" : "turning diameter at end", D, "m");
	sim_measure(res, steady ? "steady speed" : "speed at end", end.U / PMM_SIM_KNOT, "kn");
	sim_measure(res, steady ? "steady speed ratio" : "speed ratio at end", end.U / R->U_app, "-");
	sim_measure(res, steady ? "steady yaw rate" : "yaw rate at end", side * end.r / SIM_DEG, "deg/s");
	sim_measure(res, steady ? "steady r'" : "r' at end", side * end.rp, "-");
	sim_measure(res, steady ? "steady drift angle" : "drift angle at end", side * end.beta / SIM_DEG, "deg");
	if (!steady) {
		double d[S_DIM];
		sim_run_deriv(R, d);
		double Udot = (end.u * d[S_U] + end.v * d[S_V]) / end.U;
		sim_measure(res, "rate of change of speed at end", 60.0 * Udot / PMM_SIM_KNOT, "kn/min");
		sim_measure(res, "rate of change of yaw rate at end", 60.0 * side * d[S_R] / SIM_DEG, "deg/s/min");
	}
	/* relative change of r over the last 90 deg of the turn */
	sim_measure(res, "unsteadiness", dr, "-");
}

/* The heading levels: every 90 deg, and the end. */
static double next_level(double done, double end)
{
	double nx = (floor(done / 90.0 + 1e-9) + 1.0) * 90.0;
	return nx < end ? nx : end;
}

static void log_level(turn_log *g, const sim_run *R, double level, double end)
{
	pmm_sim_sample s;
	sim_run_sample(R, &s);
	if (fabs(level - 90.0) < 1e-9) {
		g->at90 = s;
		g->have90 = 1;
	}
	if (fabs(level - 180.0) < 1e-9) {
		g->at180 = s;
		g->have180 = 1;
	}
	if (fabs(level - (end - 90.0)) < 1e-9)
		g->before_end = s;
	if (fabs(level - end) < 1e-9) {
		g->atend = s;
		g->haveend = 1;
	}
}

static void start_turn(sim_run *R, const pmm_sim_manoeuvre *m)
{
	if (m->kind != PMM_SIM_TURN)
		sim_run_engine(R, rate_of(m));
	else if (!isnan(m->rate))
		sim_run_engine(R, m->rate);
	sim_run_rudder(R, R->helm * m->side * m->rudder * SIM_DEG);
}

int sim_turn(sim_run *R, const pmm_sim_manoeuvre *m)
{
	turn_log g = { 0 };
	double side = m->side, end = m->heading_end, done = 0.0;
	g.before_end.r = NAN;
	start_turn(R, m);
	double tl = t_limit(R);
	int st = PMM_OK;
	while (done < end && !st) {
		double level = next_level(done, end);
		sim_event ev[3] = {
			{ EV_HEADING, side * level * SIM_DEG, m->side },
			{ EV_SPEED, R->cfg->stop_speed * R->U_app, -1 },
			{ EV_YAWACC, 0.0, -m->side },
		};
		int nev = m->kind == PMM_SIM_TURN ? 1 : (g.rmax == 0.0 ? 3 : 2);
		int hit;
		st = sim_run_until(R, tl, ev, nev, &hit);
		if (st)
			break;
		if (hit == 0) {
			log_level(&g, R, level, end);
			sim_run_mark(R, PMM_SIM_EV_HEADING);
			done = level;
		} else if (hit == 1) {
			g.stopped = 1;
			sim_run_mark(R, PMM_SIM_EV_STOPPED);
			break;
		} else if (hit == 2) {
			g.rmax = R->y[S_R];
			g.trmax = R->t;
		} else {
			st = sim_fail(R->res, PMM_EFAILED,
				      "the heading change reached only %.1f deg of %.0f in %.4g s",
				      side * R->y[S_PSI] / SIM_DEG, end, R->t);
		}
	}
	if (m->kind != PMM_SIM_TURN && g.rmax == 0.0) {
		g.rmax = R->y[S_R];
		g.trmax = R->t;
	}
	turn_measures(R, m, &g);
	if (g.stopped)
		sim_fail(R->res, PMM_OK, "the ship stopped (u < %g U_app) after %.1f deg of heading change",
			 R->cfg->stop_speed, side * R->y[S_PSI] / SIM_DEG);
	return st;
}

int sim_straight(sim_run *R, const pmm_sim_manoeuvre *m)
{
	if (!isnan(m->rate))
		sim_run_engine(R, m->rate);
	if (m->rudder != 0.0)
		sim_run_rudder(R, R->helm * m->side * m->rudder * SIM_DEG);
	int hit;
	int st = sim_run_until(R, m->hold * R->t_unit, NULL, 0, &hit);
	pmm_sim_sample s;
	sim_run_sample(R, &s);
	sim_measure(R->res, "speed ratio", s.U / R->U_app, "-");
	sim_measure(R->res, "final speed", s.U / PMM_SIM_KNOT, "kn");
	sim_measure(R->res, "heading change", s.psi / SIM_DEG, "deg");
	sim_measure(R->res, "distance", s.x, "m");
	sim_measure(R->res, "lateral deviation", s.y, "m");
	sim_measure(R->res, "final r'", s.rp, "-");
	return st;
}

/* Pull-out: turn with the rudder until the heading has changed by
 * heading_end, then rudder amidships and hold. A stable ship's yaw rate
 * decays to zero; an unstable ship's settles at a residual rate. */
int sim_pullout(sim_run *R, const pmm_sim_manoeuvre *m)
{
	sim_run_rudder(R, R->helm * m->side * m->rudder * SIM_DEG);
	double side = m->side;
	sim_event ev = { EV_HEADING, side * m->heading_end * SIM_DEG, m->side };
	int hit;
	int st = sim_run_until(R, t_limit(R), &ev, 1, &hit);
	if (!st && hit != 0)
		st = sim_fail(R->res, PMM_EFAILED, "the turn did not reach %.0f deg", m->heading_end);
	if (st)
		return st;
	pmm_sim_sample before;
	sim_run_sample(R, &before);
	sim_measure(R->res, "yaw rate before", side * before.r / SIM_DEG, "deg/s");
	sim_measure(R->res, "r' before", side * before.rp, "-");
	sim_run_rudder(R, 0.0);
	double t_order = R->t;
	double t_hold = t_order + m->hold * R->t_unit;
	sim_event half = { EV_YAWRATE, 0.5 * before.r, -m->side };
	st = sim_run_until(R, t_hold, &half, 1, &hit);
	if (!st && hit == 0)
		sim_measure(R->res, "time to half yaw rate", R->t - t_order, "s");
	/* then hold until the whole state settles (docs/simulation.md,
	 * "Steady"), at most to the end of the hold */
	sim_calm calm;
	sim_calm_reset(&calm);
	int settled = 0;
	while (!st && !settled && R->t < t_hold - 1e-9 * R->t_unit) {
		st = sim_run_until(R, fmin(R->t + R->t_unit, t_hold), NULL, 0, &hit);
		settled = !st && sim_calm_update(&calm, R);
	}
	pmm_sim_sample after;
	sim_run_sample(R, &after);
	sim_run_mark(R, PMM_SIM_EV_STEADY);
	if (settled) {
		sim_measure(R->res, "residual yaw rate", side * after.r / SIM_DEG, "deg/s");
		sim_measure(R->res, "residual r'", side * after.rp, "-");
		sim_measure(R->res, "time to settle", R->t - t_order, "s");
	} else {
		double d[S_DIM];
		sim_run_deriv(R, d);
		sim_measure(R->res, "yaw rate at end (not settled)", side * after.r / SIM_DEG, "deg/s");
		sim_measure(R->res, "r' at end (not settled)", side * after.rp, "-");
		sim_measure(R->res, "rate of change of yaw rate at end", 60.0 * side * d[S_R] / SIM_DEG, "deg/s/min");
	}
	return st;
}

int sim_stop(sim_run *R, const pmm_sim_manoeuvre *m)
{
	R->res->astern_overlay = R->eom.astern != NULL;
	sim_run_engine(R, rate_of(m));
	if (m->rudder != 0.0)
		sim_run_rudder(R, R->helm * m->side * m->rudder * SIM_DEG);
	sim_event ev = { EV_SURGE, R->cfg->stop_speed * R->U_app, -1 };
	int hit;
	int st = sim_run_until(R, t_limit(R), &ev, 1, &hit);
	if (!st && hit != 0)
		st = sim_fail(R->res, PMM_EFAILED, "the ship did not stop in %.4g s", R->t);
	if (st)
		return st;
	sim_run_mark(R, PMM_SIM_EV_STOPPED);
	/* From u = stop_speed U_app to rest at the deceleration of the moment:
	 * the remaining time and distances of a constant deceleration. */
	double d[S_DIM];
	sim_run_deriv(R, d);
	double a = d[S_U], dt = a < 0.0 ? -R->y[S_U] / a : 0.0;
	sim_measure(R->res, "track reach", R->y[S_S] + 0.5 * d[S_S] * dt, "m");
	sim_measure(R->res, "head reach", R->y[S_X] + 0.5 * d[S_X] * dt, "m");
	sim_measure(R->res, "lateral deviation", R->y[S_Y] + 0.5 * d[S_Y] * dt, "m");
	sim_measure(R->res, "time to stop", R->t + dt, "s");
	sim_measure(R->res, "heading change", R->y[S_PSI] / SIM_DEG, "deg");
	sim_measure(R->res, "astern overlay", R->eom.astern != NULL, "-");
	return PMM_OK;
}
