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

static void wrap_rhs(sim_run *R, void *user)
{
	eta_sys *w = user;
	w->e = &R->eom;
	R->sys.function = rhs_eta;
	R->sys.params = w;
}

int pmm_sensitivity_run_eta(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		    const pmm_sim_manoeuvre *m, int eta_def, pmm_sim_result *res)
{
	if (eta_def == PMM_ETA_RATE_SPEED)
		return pmm_sim_run(s, cfg, m, res);
	if (!s || !cfg || !m || !res || (eta_def != PMM_ETA_RATE && eta_def != PMM_ETA_RATE_TOTAL))
		return PMM_EINVAL;
	if (m->kind != PMM_SIM_TURN && m->kind != PMM_SIM_ZIGZAG && m->kind != PMM_SIM_STRAIGHT)
		return PMM_EINVAL;
	/* the simulator's own checks, set-up and dispatcher, on the wrapped
	 * right-hand side */
	eta_sys w = {NULL, eta_def};
	return sim_manoeuvre_run(s, cfg, m, res, wrap_rhs, &w);
}
