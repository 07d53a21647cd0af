/* The simulator with another definition of the propulsion ratio eta, for
 * the sensitivity sweeps. The equations of motion compute eta = ramp(t) U0 /
 * max(u, floor) from the engine ramp; a wrapper of the right-hand side
 * scales the ramp (its values and its rate) by the factor that turns that
 * expression into the definition wanted, so the simulator's own code does
 * the rest: n/n0 needs max(u, floor)/U0, (n/n0)(U0/U) needs max(u, floor)/U.
 * Only manoeuvres whose events do not call the right-hand side directly
 * (turn, zig-zag, straight run) can be run this way. */
#include "sim_private.h"

#include <pmm/sensitivity.h>

#include <math.h>
#include <string.h>

typedef struct eta_sys {
	sim_eom *e;
	int def;
} eta_sys;

static int rhs_eta(double t, const double y[], double dydt[], void *params)
{
	const eta_sys *w = params;
	sim_eom c = *w->e;
	double u = fmax(y[S_U], c.u_eta), U = fmax(hypot(y[S_U], y[S_V]), c.u_floor);
	double f = w->def == PMM_ETA_RATE ? u / c.U0 : u / U;
	c.engine.v0 *= f;
	c.engine.v1 *= f;
	c.engine.rate *= f;
	w->e->nrhs++;
	return sim_eom_rhs(t, y, dydt, &c);
}

/* As the simulator's result reset: keep the arrays, clear the rest. */
static void reset(pmm_sim_result *r, int kind)
{
	pmm_sim_result keep = *r;
	memset(r, 0, sizeof *r);
	r->sample = keep.sample;
	r->event = keep.event;
	r->spiral = keep.spiral;
	r->cap_sample_ = keep.cap_sample_;
	r->cap_event_ = keep.cap_event_;
	r->cap_spiral_ = keep.cap_spiral_;
	r->kind = kind;
}

int pmm_sim_run_eta(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		    const pmm_sim_manoeuvre *m, int eta_def, pmm_sim_result *res)
{
	if (eta_def == PMM_ETA_RATE_SPEED)
		return pmm_sim_run(s, cfg, m, res);
	if (!s || !cfg || !m || !res || (eta_def != PMM_ETA_RATE && eta_def != PMM_ETA_RATE_TOTAL))
		return PMM_EINVAL;
	if (m->kind != PMM_SIM_TURN && m->kind != PMM_SIM_ZIGZAG && m->kind != PMM_SIM_STRAIGHT)
		return PMM_EINVAL;
	/* the simulator checks the orders and limits */
	int st = pmm_sim_run(s, cfg, m, res);
	if (st == PMM_ERANGE || st == PMM_EINVAL || st == PMM_ENOMEM)
		return st;
	reset(res, m->kind);
	sim_run R;
	st = sim_run_init(&R, s, cfg, m->speed, res);
	if (st)
		return sim_fail(res, st, "cannot set up the integrator");
	eta_sys w = {&R.eom, eta_def};
	R.sys.function = rhs_eta;
	R.sys.params = &w;
	st = m->kind == PMM_SIM_TURN ? sim_turn(&R, m)
	     : m->kind == PMM_SIM_ZIGZAG ? sim_zigzag(&R, m) : sim_straight(&R, m);
	res->nrhs = R.eom.nrhs;
	sim_run_free(&R);
	res->status = st;
	return st;
}
