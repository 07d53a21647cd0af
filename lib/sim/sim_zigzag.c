/* The zig-zag manoeuvre delta/psi (ITTC 7.5-04-02-01, IMO MSC.137(76)):
 * rudder to delta on the first side (the first execute, t = 0); when the
 * heading change reaches psi on that side the rudder goes to delta on the
 * other side (the second execute), and so on: execute k + 1 is the k-th
 * rudder reversal, as ITTC and IMO number them. The k-th overshoot angle is
 * the heading's extreme after the (k + 1)-th execute (the r = 0 crossing,
 * located) measured beyond that execute's heading, +psi or -psi from the
 * approach course, not from the approach course itself. The side of the
 * first rudder order is the result's side (the overshoots of a ship with
 * propeller asymmetry depend on it). Measures: overshoots, time to second execute
 * (ITTC's initial turning time), time to third execute, the time from each
 * reversal to its extreme (time to check yaw), the period (second to fourth
 * execute: one full cycle) and the distance sailed to the second execute
 * (IMO's initial turning ability, for the 10/10 test). */
#include "sim_private.h"

#include <math.h>

static const char *const overshoot_name[8] = {
	"overshoot 1", "overshoot 2", "overshoot 3", "overshoot 4",
	"overshoot 5", "overshoot 6", "overshoot 7", "overshoot 8",
};
static const char *const check_name[8] = {
	"time to check yaw 1", "time to check yaw 2", "time to check yaw 3",
	"time to check yaw 4", "time to check yaw 5", "time to check yaw 6",
	"time to check yaw 7", "time to check yaw 8",
};

/* Waits for the heading to reach level going in direction dir. */
static int wait_heading(sim_run *R, double level, int dir, double t_end)
{
	sim_event ev = { EV_HEADING, level, dir };
	int hit;
	int st = sim_run_until(R, t_end, &ev, 1, &hit);
	if (!st && hit != 0)
		st = sim_fail(R->res, PMM_EFAILED,
			      "the heading did not reach the execute %.1f deg by t = %.4g s",
			      level / SIM_DEG, R->t);
	return st;
}

/* Waits for the heading extreme: r crosses zero from the sign dir. */
static int wait_extreme(sim_run *R, int dir, double t_end)
{
	sim_event ev = { EV_YAWRATE, 0.0, -dir };
	int hit;
	int st = sim_run_until(R, t_end, &ev, 1, &hit);
	if (!st && hit != 0)
		st = sim_fail(R->res, PMM_EFAILED,
			      "the swing was not checked (no heading extreme) by t = %.4g s", R->t);
	return st;
}

int sim_zigzag(sim_run *R, const pmm_sim_manoeuvre *m)
{
	double psi_e = m->psi * SIM_DEG, delta = m->rudder * SIM_DEG;
	double t_end = R->t + R->cfg->t_max * R->t_unit;
	double t_exec[8] = { 0 }; /* t_exec[k]: execute k + 2, reversal k + 1 */
	int dir = m->side, st = PMM_OK, k;
	sim_run_rudder(R, R->helm * dir * delta);
	sim_run_mark(R, PMM_SIM_EV_EXECUTE);
	for (k = 0; k < m->overshoots && !st; k++) {
		double level = dir * psi_e;
		st = wait_heading(R, level, dir, t_end);
		if (st)
			break;
		t_exec[k] = R->t;
		sim_run_mark(R, PMM_SIM_EV_EXECUTE);
		if (k == 0)
			sim_measure(R->res, "initial turning distance", R->y[S_S], "m");
		sim_run_rudder(R, -R->helm * dir * delta);
		st = wait_extreme(R, dir, t_end);
		if (st)
			break;
		sim_run_mark(R, PMM_SIM_EV_EXTREME);
		sim_measure(R->res, overshoot_name[k], dir * (R->y[S_PSI] - level) / SIM_DEG, "deg");
		sim_measure(R->res, check_name[k], R->t - t_exec[k], "s");
		dir = -dir;
	}
	if (k >= 1)
		sim_measure(R->res, "time to second execute", t_exec[0], "s");
	if (k >= 2)
		sim_measure(R->res, "time to third execute", t_exec[1], "s");
	/* the period wants the fourth execute: sail to it if not yet there */
	if (!st && k >= 2 && k < 3) {
		st = wait_heading(R, dir * psi_e, dir, t_end);
		if (!st)
			t_exec[2] = R->t;
	}
	if (!st && k >= 2)
		sim_measure(R->res, "period", t_exec[2] - t_exec[0], "s");
	return st;
}
