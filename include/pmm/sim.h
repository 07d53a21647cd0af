/* pmm/sim.h: 3-DOF (surge, sway, yaw) manoeuvre simulation of a model file
 * condition, the standard manoeuvres and their measures (IMO MSC.137(76),
 * ITTC 7.5-04-02-01), and the IMO criteria check.
 *
 * The equations of motion are equation (5) of the Esso Osaka paper in the
 * prime system made non-dimensional with the instantaneous speed
 * U = sqrt(u^2 + v^2), the rigid-body terms added from the mass properties;
 * docs/simulation.md writes them out with every sign convention. Axes: x
 * forward, y to starboard, heading psi and yaw rate r positive to starboard
 * (SNAME); earth axes x0 along the approach course, y0 to its starboard.
 * The rudder angle delta is the model's own (SNAME: positive = trailing edge
 * to port, a port turn when N'delta < 0); manoeuvres are ordered by side
 * (starboard / port) and the ship finds which delta sign turns it to
 * starboard from its own coefficients.
 *
 * Integration: GSL odeiv2 (rk8pd by default), error control per component
 * scaled by the ship length and the approach speed; executes, heading
 * crossings and turning points are located to the integrator's accuracy by
 * regula falsi on exact re-steps, not to the nearest step.
 *
 * Use: pmm_sim_ship_new (compile a condition, once), pmm_sim_config_default
 * and pmm_sim_manoeuvre_default (then change what you need), pmm_sim_run,
 * read the result's measures, pmm_sim_result_free. A ship is immutable after
 * creation: several threads may run manoeuvres on one ship at once. */
#ifndef PMM_SIM_H
#define PMM_SIM_H

#include <pmm/error.h>
#include <pmm/model.h>
#include <stddef.h>

/* ---- defaults (docs/simulation.md says why) ---- */
#define PMM_SIM_DEFAULT_RTOL 1e-8          /* relative (and scaled absolute) tolerance */
#define PMM_SIM_DEFAULT_RUDDER_RATE 2.33   /* deg/s at full scale */
#define PMM_SIM_DEFAULT_RUDDER_MAX 35.0    /* deg: the largest rudder order allowed */
#define PMM_SIM_DEFAULT_R_MAX 4.0          /* runaway when |r| L / U_ref > this */
#define PMM_SIM_DEFAULT_SPEED_MAX 3.0      /* runaway when U / U_ref > this */
#define PMM_SIM_DEFAULT_STOP_SPEED 0.02    /* "stopped" when u / U_approach < this */
#define PMM_SIM_DEFAULT_T_MAX 2000.0       /* longest manoeuvre, in units L / U_approach */
#define PMM_SIM_KNOT 0.514444444444444444  /* m/s */

enum pmm_sim_kind {
	PMM_SIM_STRAIGHT = 0,   /* straight run, rudder amidships: a check */
	PMM_SIM_TURN,           /* turning circle */
	PMM_SIM_ZIGZAG,         /* zig-zag delta/psi */
	PMM_SIM_SPIRAL,         /* direct spiral (Dieudonne) */
	PMM_SIM_REVERSE_SPIRAL, /* reverse spiral (Bech), as steady states */
	PMM_SIM_STOP,           /* crash stop, optionally with rudder */
	PMM_SIM_COAST,          /* coasting turn: engine stopped at the rudder order */
	PMM_SIM_ACCEL,          /* accelerating turn from low speed, full power */
	PMM_SIM_PULLOUT,        /* pull-out: steady turn, then rudder amidships */
	PMM_SIM_KIND_COUNT
};

enum pmm_sim_stepper { PMM_SIM_RK8PD = 0, PMM_SIM_RKF45 = 1, PMM_SIM_RKCK = 2, PMM_SIM_STEPPER_COUNT };

/* The steppers' names "rk8pd", "rkf45", "rkck" (GSL odeiv2's): _parse gives
 * the stepper (-1 if unknown), _name the name (NULL out of range). */
int pmm_sim_stepper_parse(const char *s);
const char *pmm_sim_stepper_name(int stepper);

/* How a run is integrated and what counts as divergence. */
typedef struct pmm_sim_config {
	int full_scale;       /* 1: full scale (Froude scaling by the model's scale
			       * factor); 0: model scale. Default 1. */
	int stepper;          /* enum pmm_sim_stepper; default rk8pd */
	double rtol;          /* relative tolerance; the absolute one is rtol times
			       * L (positions), U0 (velocities), U0/L (yaw rate) */
	double rudder_rate;   /* servo rate, deg/s at FULL scale (model scale runs
			       * use rate * sqrt(scale)); > 0, INFINITY = step */
	double rudder_max;    /* deg: a rudder order beyond it is refused (ERANGE) */
	double engine_time;   /* s at full scale for an engine order to take effect
			       * (linear ramp of the rate); 0 = at once (default) */
	double r_max;         /* runaway yaw rate: |r| L / U_ref, U_ref = max(U, U_app) */
	double speed_max;     /* runaway speed: U / U_app */
	double stop_speed;    /* u / U_app below which a stopping ship is stopped */
	double t_max;         /* longest manoeuvre (per spiral step) in L / U_app */
	double record_dt;     /* time-history interval, s at the run's scale:
			       * 0 none (fast), < 0 every accepted step */
	int paper_rigid_body; /* 1: the centripetal term of Y and N is m' r' as in
			       * eq. (5) (u/U = 1); 0 (default): exact m' (u/U) r' */
} pmm_sim_config;

void pmm_sim_config_default(pmm_sim_config *c);

/* What to sail. Angles in degrees (as people give them). */
typedef struct pmm_sim_manoeuvre {
	int kind;             /* enum pmm_sim_kind */
	int side;             /* +1 starboard, -1 port: the (first) rudder order */
	double rudder;        /* rudder angle magnitude, deg (zig-zag delta) */
	double psi;           /* zig-zag: heading change at the executes, deg */
	double speed;         /* approach (initial) speed over the model's U0 */
	double rate;          /* propeller rate n/n0 during the manoeuvre; NaN =
			       * the default of the kind: the approach rate
			       * (= speed) for turn, zig-zag, spirals, pull-out;
			       * -speed (as far astern as ahead) for stop; 0 for
			       * coast; 1 (full power) for accel */
	double heading_end;   /* turn, coast, accel, pull-out: heading change at
			       * which the turn ends, deg (default 360) */
	int overshoots;       /* zig-zag: overshoots to sail (default 3, 1..8) */
	double spiral_max;    /* spirals: largest rudder angle, deg (default 25)
			       * reverse spiral: largest r' (default 0.6) */
	double spiral_step;   /* spirals: rudder step, deg (default 1), reverse
			       * spiral: r' step (default 0.01) */
	double hold;          /* straight, pull-out: duration after the order;
			       * direct spiral: longest hold per step; in
			       * L / U_app (defaults 20, 120, 200); pull-out and
			       * spiral steps end earlier when steady */
} pmm_sim_manoeuvre;

void pmm_sim_manoeuvre_default(pmm_sim_manoeuvre *m, int kind);

/* Names "straight", "turn", "zigzag", "spiral", "reverse-spiral", "stop",
 * "coast", "accel", "pullout". _kind_name returns NULL out of range;
 * _kind_parse returns the kind or -1. */
const char *pmm_sim_kind_name(int kind);
int pmm_sim_kind_parse(const char *name);

/* ---- the ship ---- */

typedef struct pmm_sim_ship pmm_sim_ship;

/* Compiles condition cond (regime ahead) of m for simulation, with the
 * astern overlay of the same h/T (the model's PMM_REGIME_ASTERN condition)
 * if the model has one. The model needs Lpp and the condition U0 and its
 * mass properties; a missing scale factor means 1 (info.scale_given = 0).
 * Returns PMM_OK with *out owned by the caller, PMM_EINVAL, PMM_EDATA (err
 * says what is missing or why the mass matrix is unusable), PMM_ERANGE,
 * PMM_ENOMEM. The ship does not refer to m afterwards. */
int pmm_sim_ship_new(const pmm_model *m, size_t cond, pmm_sim_ship **out,
		     pmm_error *err);
void pmm_sim_ship_free(pmm_sim_ship *s);

typedef struct pmm_sim_ship_info {
	double h_T, Fn;
	double lpp;         /* model Lpp, m */
	double scale;       /* lambda (1 when not given) */
	int scale_given;
	double U0;          /* model-scale approach speed of the condition, m/s */
	double mass[PMM_MASS_COUNT];
	int has_astern;     /* 1 if the astern X overlay was found */
	int helm;           /* delta sign that turns to starboard: +1 or -1 */
	/* The tested range of the condition (pmm/model.h; docs/model-file.md):
	 * has_range 0 when the model file records none (the reference models),
	 * and the simulator then cannot check it. astern_eta: the astern
	 * overlay's eta range, used while eta < 0 (NaN when none). */
	int has_range;
	pmm_range range[PMM_RANGE_COUNT];
	pmm_range astern_eta;
} pmm_sim_ship_info;

void pmm_sim_ship_get_info(const pmm_sim_ship *s, pmm_sim_ship_info *info);

/* Linear derivatives at straight running (v' = r' = delta = 0, eta = 1),
 * by central differences of the compiled model, and the stability
 * criterion C = Y'v N'r - N'v (Y'r - m') (x'G = 0 form; C > 0: straight
 * running is stable, C < 0: unstable, the direct spiral has a loop). */
typedef struct pmm_sim_linear {
	double Yv, Yr, Yd, Nv, Nr, Nd, m, C;
	double r_per_delta; /* steady r' per rad of delta, linear theory */
} pmm_sim_linear;

int pmm_sim_linearise(const pmm_sim_ship *s, pmm_sim_linear *lin);

/* ---- results ---- */

/* A named measure. name and unit are static strings. length: 1 when the
 * unit is a length (m), so that reports can also give it in ship lengths
 * (value / result.L). */
typedef struct pmm_sim_measure {
	const char *name;
	double value;
	const char *unit;
	int length;
	int outside;  /* 1: taken after the manoeuvre had left the model's tested
		       * range (result.range_warn says where) */
} pmm_sim_measure;

/* The first time a run left the tested range of one quantity (one warning
 * per quantity and run). quantity: enum pmm_range_index; lo, hi: the range
 * (eta, v', r', u' plain, delta and beta in rad); t (s, the run's scale) and
 * heading (heading change from the approach course, deg) where the value
 * crossed the bound, located to the integrator's accuracy by regula falsi
 * on exact re-steps (NaN for the reverse spiral, which has no time); value:
 * the bound crossed there (or the first value outside, for a state that
 * starts outside or a reverse-spiral point); extreme: the farthest value
 * beyond the range seen at the integration steps of the whole run. */
typedef struct pmm_sim_range_warning {
	int quantity;
	double lo, hi;
	double t, heading;
	double value, extreme;
} pmm_sim_range_warning;

#define PMM_SIM_MAX_MEASURES 64

/* One time-history sample, at the run's scale: t s, x0 y0 m, psi rad, u v
 * m/s, r rad/s, delta rad (actual rudder), eta, U m/s, beta = atan2(-v, u)
 * rad (drift angle), rp = r L / U. */
typedef struct pmm_sim_sample {
	double t, x, y, psi, u, v, r, delta, eta, U, beta, rp;
} pmm_sim_sample;

enum pmm_sim_event_kind {
	PMM_SIM_EV_ORDER = 1,    /* a rudder or engine order */
	PMM_SIM_EV_EXECUTE = 2,  /* zig-zag execute (heading reached +-psi) */
	PMM_SIM_EV_EXTREME = 3,  /* heading extreme (r = 0) */
	PMM_SIM_EV_HEADING = 4,  /* heading crossing of a turn (90, 180 ... deg) */
	PMM_SIM_EV_STOPPED = 5,  /* stopping: the ship is stopped */
	PMM_SIM_EV_STEADY = 6    /* a spiral or pull-out step ended */
};

typedef struct pmm_sim_event {
	int kind;
	pmm_sim_sample at;
} pmm_sim_event;

/* One point of a spiral: the model's delta (rad), the steady r' and
 * speed, drift angle; branch 0 on the way down (starboard to port), 1 on
 * the way back; steady 1 when the settling test passed (direct spiral). */
typedef struct pmm_sim_spiral_point {
	double delta, rp, U, beta;
	int branch, steady;
	int outside; /* 1: the point's state is outside the tested range */
} pmm_sim_spiral_point;

/* Everything a run gives. Initialise with pmm_sim_result_init, free the
 * arrays with pmm_sim_result_free (the struct itself is the caller's).
 * On divergence status is PMM_EDIVERGE, message says what ran away and
 * when, and the measures found before it are kept. */
typedef struct pmm_sim_result {
	int kind;
	int status;
	char message[256];
	int full_scale;
	int side;            /* the (first) rudder order's side: +1 starboard,
			      * -1 port (a zig-zag's overshoots depend on it) */
	double L, U_app;     /* ship length and approach speed at the run's scale */
	double scale;        /* the scale factor used (1 at model scale) */
	int astern_overlay;  /* stop: 1 astern X block used, 0 none in the model */
	size_t nmeasure;
	pmm_sim_measure measure[PMM_SIM_MAX_MEASURES];
	pmm_sim_sample *sample;
	size_t nsample, cap_sample_;
	pmm_sim_event *event;
	size_t nevent, cap_event_;
	pmm_sim_spiral_point *spiral;
	size_t nspiral, cap_spiral_;
	long nrhs, nsteps, nrejected;
	/* the tested range: range_checked 0 when the model records none (then
	 * nothing can be said); one warning per quantity that was left */
	int range_checked;
	size_t nrange_warn;
	pmm_sim_range_warning range_warn[PMM_RANGE_COUNT];
} pmm_sim_result;

/* Writes a one-line description of warning w ("eta left the tested range
 * [0.5, 1.5] at t = 412 s, heading change 91.2 deg: 1.5 there, 2.31 at
 * most") into buf (size bytes), angles in degrees. Returns buf. */
char *pmm_sim_range_describe(const pmm_sim_range_warning *w, char *buf,
			     size_t size);

void pmm_sim_result_init(pmm_sim_result *r);
void pmm_sim_result_free(pmm_sim_result *r);

/* The value of the measure named name, NaN when absent. */
double pmm_sim_result_get(const pmm_sim_result *r, const char *name);

/* Sails manoeuvre m with ship s. res must have been initialised; earlier
 * content is discarded. Returns PMM_OK; PMM_EDIVERGE (a runaway or a
 * non-finite state: res->message); PMM_EFAILED (the integrator failed, or
 * the manoeuvre did not complete in t_max: res->message); PMM_ERANGE (a
 * rudder order beyond cfg->rudder_max, a bad speed or tolerance);
 * PMM_EINVAL; PMM_ENOMEM. */
int pmm_sim_run(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		const pmm_sim_manoeuvre *m, pmm_sim_result *res);

/* ---- IMO MSC.137(76) criteria ---- */

typedef struct pmm_sim_imo_row {
	const char *criterion; /* static text */
	double value, limit;   /* in unit */
	const char *unit;
	int pass;              /* 1 pass, 0 fail, -1 not evaluated (see note) */
	char note[320];
} pmm_sim_imo_row;

#define PMM_SIM_IMO_ROWS 8

/* Sails the manoeuvres of the criteria at speed (over U0): 35 deg turning
 * circles to both sides (advance <= 4.5 L, tactical diameter <= 5 L), 10/10
 * zig-zags both sides (first overshoot <= 10, 5 + 0.5 L/V or 20 deg by L/V;
 * second <= 25, 17.5 + 0.75 L/V or 40 deg), 20/20 (first <= 25 deg), and
 * the crash stop (track reach <= 15 L). rows must hold PMM_SIM_IMO_ROWS;
 * *nrows receives the count; conditions: the criteria are for deep water
 * (h/T >= 4 taken as deep) at the test speed, and *conditions (if not
 * NULL, size bytes) says when they are not met. A row whose manoeuvre
 * diverged has pass -1 and the message in its note. Returns PMM_OK or the
 * first hard error (not divergence). */
int pmm_sim_imo(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		double speed, pmm_sim_imo_row *rows, size_t *nrows,
		char *conditions, size_t size);

#endif
