/* pmm/sensitivity.h: sensitivity of the predicted manoeuvres to what the
 * PMM tests do not measure. The paper gives no mass distribution (I'z, x'G),
 * no rudder rate and no definition of the propulsion ratio eta, and blames
 * the unknown mass distribution for its largest discrepancies; a sweep of
 * each shows by how much each matters. Parameters:
 * - the radius of gyration k/L about the origin: I'z = m' (k/L)^2 (the
 *   reference models assume 0.25, I'z = m'/16);
 * - x'G, the centre of gravity forward of the origin over L, with I'z held
 *   (I'z is about the origin in the equations of motion);
 * - the rudder rate, deg/s at full scale (2.33 assumed);
 * - the definition of eta: (n/n0)(U0/u) (default), n/n0 (the rate ratio
 *   alone: the propeller loading stays at its approach value), or
 *   (n/n0)(U0/U) (total speed in place of the surge speed).
 * Each point changes one parameter from the model's own values and sails
 * every manoeuvre; the baseline is the model as it is. */
#ifndef PMM_SENSITIVITY_H
#define PMM_SENSITIVITY_H

#include <pmm/sim.h>

enum pmm_sensitivity_param {
	PMM_SENS_BASE = -1,       /* the model as it is */
	PMM_SENS_GYRATION = 0,    /* k/L */
	PMM_SENS_XG = 1,          /* x'G */
	PMM_SENS_RUDDER_RATE = 2, /* deg/s full scale */
	PMM_SENS_ETA = 3,         /* enum pmm_eta_definition, as a number */
	PMM_SENS_PARAMS = 4
};

enum pmm_eta_definition {
	PMM_ETA_RATE_SPEED = 0, /* (n/n0)(U0/u): the simulator's own */
	PMM_ETA_RATE = 1,       /* n/n0 */
	PMM_ETA_RATE_TOTAL = 2, /* (n/n0)(U0/U), U = sqrt(u^2 + v^2) */
	PMM_ETA_COUNT = 3
};

/* "(n/n0)(U0/u)", "n/n0", "(n/n0)(U0/U)"; NULL for an unknown value. */
const char *pmm_sensitivity_eta_text(int def);
/* The names "rate-speed", "rate", "rate-total" (NULL out of range), and
 * back: _parse also takes "default" (rate-speed); -1 if unknown. */
const char *pmm_sensitivity_eta_name(int def);
int pmm_sensitivity_eta_parse(const char *s);
/* "radius of gyration k/L", "x'G", "rudder rate", "eta definition";
 * "baseline" for PMM_SENS_BASE, NULL out of range. */
const char *pmm_sensitivity_param_name(int param);

/* pmm_sim_run with another definition of eta (turn, zig-zag and straight
 * runs only: PMM_EINVAL for the others; PMM_ETA_RATE_SPEED is pmm_sim_run
 * itself). Histories record the simulator's own eta. */
int pmm_sensitivity_run_eta(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		    const pmm_sim_manoeuvre *m, int eta_def, pmm_sim_result *res);

#define PMM_SENS_MAX_MANOEUVRES 8

typedef struct pmm_sensitivity_point {
	int param;                /* enum pmm_sensitivity_param */
	double value;
	double Iz, xG;            /* the mass properties used */
	int status[PMM_SENS_MAX_MANOEUVRES];
	char message[PMM_SENS_MAX_MANOEUVRES][160];
	size_t nmeasure[PMM_SENS_MAX_MANOEUVRES];
	pmm_sim_measure measure[PMM_SENS_MAX_MANOEUVRES][PMM_SIM_MAX_MEASURES];
	double L;                 /* ship length of the runs */
} pmm_sensitivity_point;

typedef struct pmm_sensitivity_sweep {
	int param;
	size_t n;
	const double *values;
} pmm_sensitivity_sweep;

/* Sails manoeuvres man[0..nman) with condition cond of model m, first as
 * it is (point 0, PMM_SENS_BASE), then once per value of every sweep.
 * *points (*npoints of them) is the caller's (free). A manoeuvre that
 * diverges at a point is recorded in its status and message, not an error.
 * Codes: PMM_EINVAL, PMM_ERANGE (a radius of gyration <= 0, a rudder rate
 * <= 0, an unknown eta definition, too many manoeuvres), the ship's errors
 * (PMM_EDATA: err says why, e.g. an x'G that makes the mass matrix
 * singular), PMM_ENOMEM. */
int pmm_sensitivity_run(const pmm_model *m, size_t cond, const pmm_sim_config *cfg,
			const pmm_sim_manoeuvre *man, size_t nman,
			const pmm_sensitivity_sweep *sweeps, size_t nsweep,
			pmm_sensitivity_point **points, size_t *npoints, pmm_error *err);

/* The value of measure name at point p, manoeuvre k (NaN when absent or
 * the run failed). */
double pmm_sensitivity_get(const pmm_sensitivity_point *p, size_t k, const char *name);

#endif
