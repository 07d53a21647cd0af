/* The simulator's entry point pmm_sim_run and its one manoeuvre dispatcher:
 * checks the orders against the limits, resets the result, sets up the
 * integrator (lib/sim_integrate.c) and hands over to the manoeuvre's own
 * logic (sim_turn.c, sim_zigzag.c, sim_spiral.c, ...). Variants of the
 * equations of motion (the sensitivity's eta definitions, lib/sim_eta.c)
 * come in through the setup hook of sim_manoeuvre_run. */
#include "sim_private.h"

#include <math.h>
#include <string.h>

/* Keeps the arrays (their capacity) and clears everything else. */
void sim_result_reset(pmm_sim_result *r, int kind)
{
	const pmm_sim_result keep = *r;
	*r = (pmm_sim_result){.sample = keep.sample, .event = keep.event, .spiral = keep.spiral,
			      .cap_sample_ = keep.cap_sample_, .cap_event_ = keep.cap_event_,
			      .cap_spiral_ = keep.cap_spiral_, .kind = kind};
}

static int check_orders(const pmm_sim_config *cfg, const pmm_sim_manoeuvre *m,
			pmm_sim_result *r)
{
	if (!(cfg->rtol >= 1e-14 && cfg->rtol <= 1e-2))
		return sim_fail(r, PMM_ERANGE, "tolerance %g outside [1e-14, 1e-2]", cfg->rtol);
	if (!(cfg->rudder_rate > 0.0) || !(cfg->rudder_max > 0.0 && cfg->rudder_max <= 90.0))
		return sim_fail(r, PMM_ERANGE, "rudder rate must be > 0 and the limit in (0, 90] deg");
	if (!(cfg->stop_speed > 0.0 && cfg->stop_speed < 0.5) || !(cfg->r_max > 0.0) ||
	    !(cfg->speed_max > 1.0) || !(cfg->t_max > 0.0) || !(cfg->engine_time >= 0.0))
		return sim_fail(r, PMM_ERANGE, "bad divergence limits, stop speed, time limit or engine time");
	if (!(m->speed > 0.0 && m->speed < 10.0))
		return sim_fail(r, PMM_ERANGE, "speed %g x U0 outside (0, 10)", m->speed);
	if (m->side != 1 && m->side != -1)
		return sim_fail(r, PMM_ERANGE, "side must be +1 (starboard) or -1 (port)");
	double lim = m->kind == PMM_SIM_SPIRAL ? m->spiral_max : m->rudder;
	if (m->kind != PMM_SIM_REVERSE_SPIRAL && !(fabs(lim) <= cfg->rudder_max))
		return sim_fail(r, PMM_ERANGE,
				"rudder order %g deg beyond the limit %g deg (set the limit if the ship has it)",
				lim, cfg->rudder_max);
	if (m->kind == PMM_SIM_ZIGZAG &&
	    (!(m->psi > 0.0 && m->psi < 180.0) || m->overshoots < 1 || m->overshoots > 8 ||
	     !(m->rudder > 0.0)))
		return sim_fail(r, PMM_ERANGE, "zig-zag needs delta > 0, 0 < psi < 180 deg, 1..8 overshoots");
	if (!(m->heading_end > 0.0 && m->heading_end <= 7200.0) || !(m->hold > 0.0) ||
	    (!isnan(m->rate) && !(fabs(m->rate) < 10.0)))
		return sim_fail(r, PMM_ERANGE, "bad heading change, hold time or propeller rate");
	return PMM_OK;
}

static int dispatch(sim_run *R, const pmm_sim_manoeuvre *m)
{
	switch (m->kind) {
	case PMM_SIM_STRAIGHT: return sim_straight(R, m);
	case PMM_SIM_TURN:
	case PMM_SIM_COAST:
	case PMM_SIM_ACCEL: return sim_turn(R, m);
	case PMM_SIM_ZIGZAG: return sim_zigzag(R, m);
	case PMM_SIM_STOP: return sim_stop(R, m);
	case PMM_SIM_PULLOUT: return sim_pullout(R, m);
	default: return sim_spiral(R, m);
	}
}

int sim_manoeuvre_run(const pmm_sim_ship *s, const pmm_sim_config *cfg, const pmm_sim_manoeuvre *m,
		      pmm_sim_result *res, void (*setup)(sim_run *R, void *user), void *user)
{
	if (!s || !cfg || !m || !res)
		return PMM_EINVAL;
	if (m->kind < 0 || m->kind >= PMM_SIM_KIND_COUNT)
		return PMM_EINVAL;
	sim_result_reset(res, m->kind);
	res->side = m->side;
	int st = check_orders(cfg, m, res);
	if (st)
		return st;
	if (m->kind == PMM_SIM_REVERSE_SPIRAL)
		return sim_reverse_spiral(s, cfg, m, res);
	sim_run R;
	st = sim_run_init(&R, s, cfg, m->speed, res);
	if (st)
		return sim_fail(res, st, "cannot set up the integrator");
	if (setup)
		setup(&R, user);
	sim_range_begin(&R, &s->info);
	st = dispatch(&R, m);
	res->nrhs = R.eom.nrhs;
	sim_run_free(&R);
	res->status = st;
	return st;
}

int pmm_sim_run(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		const pmm_sim_manoeuvre *m, pmm_sim_result *res)
{
	return sim_manoeuvre_run(s, cfg, m, res, NULL, NULL);
}
