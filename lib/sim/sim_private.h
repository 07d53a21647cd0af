/* Private to lib/sim*.c: the ship's insides, the right-hand side of the
 * equations of motion, the integrator wrapper with its orders and events,
 * and the per-manoeuvre entry points that pmm_sim_run dispatches to. */
#ifndef PMM_SIM_PRIVATE_H
#define PMM_SIM_PRIVATE_H

#include <pmm/sim.h>

#include <gsl/gsl_odeiv2.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* The integrated state, at the run's scale (SI): earth-fixed position,
 * heading, body velocities, yaw rate, and the distance sailed. */
enum { S_X, S_Y, S_PSI, S_U, S_V, S_R, S_S, S_DIM };

struct pmm_sim_ship {
	pmm_model_compiled *ahead, *astern;
	pmm_sim_ship_info info;
};

/* A quantity moving from v0 (at t0) to v1 at a constant rate (> 0, may be
 * INFINITY for a step): the rudder servo and the engine telegraph. */
typedef struct sim_ramp {
	double t0, v0, v1, rate;
} sim_ramp;

double sim_ramp_value(const sim_ramp *r, double t);
double sim_ramp_end(const sim_ramp *r);

/* What the right-hand side needs; no allocation, no strings. */
typedef struct sim_eom {
	const pmm_model_compiled *ahead, *astern;
	double L, U0;        /* ship length, the model's U0, at the run's scale */
	double mass[PMM_MASS_COUNT];
	double u_floor;      /* speed floor of the prime divisions */
	double u_eta;        /* surge-speed floor of eta = (n/n0)(U0/u): a quarter of
			      * the stop speed, below any speed a measure is taken at */
	int paper_rigid;
	sim_ramp rudder, engine;
	long nrhs;
	/* the inverse mass matrix of the last added-mass matrix seen: constant
	 * for the usual models, so the 3 x 3 solve becomes a product */
	struct sim_minv {
		int valid;
		double a[3][3], inv[3][3];
	} minv;
} sim_eom;

/* gsl_odeiv2 right-hand side; params is a sim_eom. Returns GSL_SUCCESS, or
 * GSL_EBADFUNC for a non-finite derivative or a singular mass matrix. */
int sim_eom_rhs(double t, const double y[], double dydt[], void *params);

/* The prime-system state at (t, y) (accelerations zero) and the model the
 * rhs uses there. */
void sim_eom_prime(const sim_eom *e, double t, const double y[], pmm_state *s);

/* The accelerations u.', v.', r.' (prime) at prime state s, with uU = u/U
 * in the centripetal terms (ignored under paper_rigid). Returns 0, or -1
 * for a singular mass matrix. The astern model serves eta < 0. */
int sim_eom_solve(const sim_eom *e, const pmm_state *s, double uU,
		  double acc[3]);

/* ---- the integrator wrapper (lib/sim_integrate.c) ---- */

enum sim_ev_kind { EV_HEADING, EV_YAWRATE, EV_SURGE, EV_SPEED, EV_YAWACC };

typedef struct sim_event {
	int kind;
	double level;
	int dir; /* +1 upward crossing, -1 downward, 0 either */
} sim_event;

typedef struct sim_run {
	sim_eom eom;
	const pmm_sim_config *cfg;
	pmm_sim_result *res;
	gsl_odeiv2_system sys;
	gsl_odeiv2_step *step;
	gsl_odeiv2_control *ctl;
	gsl_odeiv2_evolve *evo;
	double t, h, y[S_DIM];
	double scale_abs[S_DIM];
	double t_rec;        /* next recording time */
	double U_app, t_unit; /* approach speed, L / U_app */
	double rudder_rate;  /* rad/s at the run's scale */
	double engine_time;  /* s at the run's scale */
	int helm;
	long max_steps;
	const pmm_sim_ship_info *range_info; /* the tested range (lib/sim_range.c) */
} sim_run;

/* Sets up a run of ship s at approach speed ratio `speed` (straight, at
 * the approach rate, rudder amidships) with res receiving the history. */
int sim_run_init(sim_run *R, const pmm_sim_ship *s, const pmm_sim_config *cfg,
		 double speed, pmm_sim_result *res);
void sim_run_free(sim_run *R);

/* Orders from now: rudder to delta (rad, the model's sign), engine to rate
 * n/n0. Recorded as events. */
void sim_run_rudder(sim_run *R, double delta);
void sim_run_engine(sim_run *R, double rate);

/* Integrates until t_end or the first of the nev events, located on its
 * crossing. *hit = the event's index, or -1 at t_end. Returns PMM_OK,
 * PMM_EDIVERGE or PMM_EFAILED with res->message filled. */
int sim_run_until(sim_run *R, double t_end, const sim_event *ev, int nev,
		  int *hit);

/* The sample of the current state; an event of kind at it. */
void sim_run_sample(const sim_run *R, pmm_sim_sample *s);
int sim_run_mark(sim_run *R, int kind);

/* One exact re-step of size c from (t0, y0) into y (the run is not moved;
 * the stepper is reset). Returns 0, or -1 for a non-finite state. */
int sim_run_restep(sim_run *R, double t0, const double *y0, double c, double *y);

/* A crossing function g(t, y) for sim_run_falsi. */
typedef double (*sim_gfun)(sim_run *R, const void *ctx, double t, const double *y);

/* Illinois regula falsi on exact re-steps from (t0, y0): the crossing of g
 * inside (0, H], g(t0) = g0 and g(t0 + H) = g1 of opposite signs, stopping
 * when just past it by |g| <= tol (or to 1e-10 H). *off: the offset past
 * the crossing, ybest the state there. The run is not moved. Returns 0, or
 * -1 for a non-finite re-step (*off then says where). */
int sim_run_falsi(sim_run *R, sim_gfun g, const void *ctx, double t0, const double *y0, double H,
		  double g0, double g1, double tol, double *off, double *ybest);

/* ---- steadiness (docs/simulation.md, "Steady") ---- */

#define SIM_STEADY_RATE 1e-4 /* per L/U of time, in U/U_app, v' and r' */
#define SIM_STEADY_WINDOW 3  /* consecutive intervals of L/U */

/* The whole state (U, v', r') sampled every L/U of time: calm when each
 * changed by less than SIM_STEADY_RATE over SIM_STEADY_WINDOW consecutive
 * intervals. */
typedef struct sim_calm {
	double last[3];
	int n;
} sim_calm;

void sim_calm_reset(sim_calm *c);
/* Call after each interval of L/U; returns 1 when calm. */
int sim_calm_update(sim_calm *c, const sim_run *R);

/* ---- the tested range (lib/sim_range.c) ---- */

/* Starts checking the range of in for run R (from its initial state). */
void sim_range_begin(sim_run *R, const pmm_sim_ship_info *in);
/* After the step from (t0, y0) to the run's state: warns of the first
 * crossing of each quantity (located) and updates the extremes. */
void sim_range_step(sim_run *R, double t0, const double *y0);
/* A steady state (reverse spiral): *outside = 1 if s (with drift angle
 * beta) is outside the range; warns once per quantity (no time). */
void sim_range_point(pmm_sim_result *res, const pmm_sim_ship_info *in, const pmm_state *s,
		     double beta, int *outside);

/* Derivatives at the current state. */
void sim_run_deriv(sim_run *R, double dydt[S_DIM]);

/* Adds a measure taken at time t (s) to the result, marked outside when the
 * run had left the tested range by then (silently ignored past the table's
 * size). sim_measure: a measure taken now, after everything sailed so far. */
void sim_measure_at(pmm_sim_result *r, const char *name, double value,
		    const char *unit, double t);
/* Adds a measure to the result (silently ignored past the table's size). */
void sim_measure(pmm_sim_result *r, const char *name, double value,
		 const char *unit);

/* The message of a run that ended badly (printf-like). Returns code. */
int sim_fail(pmm_sim_result *r, int code, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* ---- manoeuvres ---- */
int sim_turn(sim_run *R, const pmm_sim_manoeuvre *m);
int sim_zigzag(sim_run *R, const pmm_sim_manoeuvre *m);
int sim_stop(sim_run *R, const pmm_sim_manoeuvre *m);
int sim_pullout(sim_run *R, const pmm_sim_manoeuvre *m);
int sim_straight(sim_run *R, const pmm_sim_manoeuvre *m);
int sim_spiral(sim_run *R, const pmm_sim_manoeuvre *m);
/* ---- the entry point and the one manoeuvre dispatcher (lib/sim_manoeuvre.c) ---- */
/* Clears r but keeps its arrays (their capacity); r->kind = kind. */
void sim_result_reset(pmm_sim_result *r, int kind);
/* pmm_sim_run, with setup (when not NULL) called on the integrator once it
 * is set up and before the manoeuvre starts: the place to wrap the
 * right-hand side (lib/sim_eta.c). */
int sim_manoeuvre_run(const pmm_sim_ship *s, const pmm_sim_config *cfg, const pmm_sim_manoeuvre *m,
		      pmm_sim_result *res, void (*setup)(sim_run *R, void *user), void *user);

int sim_reverse_spiral(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		       const pmm_sim_manoeuvre *m, pmm_sim_result *res);

#define SIM_DEG (M_PI / 180.0)

#pragma GCC visibility pop

#endif
