/* pmm/synth.h: virtual PMM campaigns. A hydrodynamic model (pmm/model.h) is
 * "towed" through the test modes A-H of a test plan by a simulated planar
 * motion mechanism; the forces a dynamometer would log are written as run
 * logs with a campaign file that `pmm harmonics` and every later stage read
 * unchanged. The truth behind the data is known, so each stage can be tested
 * against it. docs/synth.md describes the plan file, the kinematics, the
 * force model, the noise model and the conventions.
 *
 * Layers, from the bottom:
 *  - pmm_synth_mechanism_at: the mechanism's motion (carriage speed U, sway
 *    position y0, heading psi) and the model's ship-axis kinematics at t;
 *  - pmm_synth_sample_at: every logged channel at t, noise-free;
 *  - pmm_synth_run: one run's log in memory, with seeded noise;
 *  - pmm_synth_plan_*: the test plan (read from an INI file or built in code);
 *  - pmm_synth_write: the whole campaign (campaign.ini, runs.csv, runs/).
 *
 * Conventions: SI inside, angles in radians; prime system with U the run's
 * nominal (mean) carriage speed, exactly as pmm harmonics non-dimensionalises;
 * the model's surge variable u = (u_ship - U0)/U0 with U0 the condition's
 * approach speed (pmm/term.h). The library never prints. */
#ifndef PMM_SYNTH_H
#define PMM_SYNTH_H

#include <pmm/campaign.h>
#include <pmm/error.h>
#include <pmm/kinematics.h>
#include <pmm/model.h>
#include <pmm/units.h>

#include <stddef.h>
#include <stdint.h>

/* ---- one run ---- */

/* A run's programme for the mechanism, SI units. Which amplitudes a mode
 * uses (the others are ignored):
 *   A, B  none: psi = drift, y0 = 0 (B differs from A only in its nominal
 *         role: the rudder grid);
 *   C     sway_amplitude:  y0 = ya sin(wt), psi = drift;
 *   D     sway_amplitude:  y0 = ya sin(wt), psi = drift + atan(y0'/U), the
 *         heading tangent to the path (v = -|V| sin(drift) exactly);
 *   E     sway_amplitude, yaw_amplitude, phase: y0 = ya sin(wt + phase),
 *         psi = drift + psia cos(wt) (phase: sway ahead of yaw);
 *   F     surge_amplitude: carriage position U t + xa sin(wt), so the
 *         carriage speed is U + xa w cos(wt); psi = drift;
 *   G     none: as A, with the drift and the rudder angle at once;
 *   H     yaw_rate: a rotating arm; the model keeps the heading psi = drift
 *         to the arm's tangent while the arm turns at r = yaw_rate, so in
 *         ship axes u = U cos(drift), v = -U sin(drift), r = yaw_rate,
 *         u. = v. = r. = 0 (U the speed of the model's origin).
 * ramp: the start-up transient, s: every oscillation amplitude is multiplied
 * by (1 - cos(pi t / ramp))/2 for t < ramp (0: no transient). */
typedef struct pmm_synth_motion {
	int mode;               /* 'A'..'H' */
	double speed;           /* nominal carriage speed U, m/s (> 0) */
	double drift;           /* drift angle beta, rad */
	double rudder;          /* rudder angle delta, rad */
	double eta;             /* propulsion ratio */
	double sway_amplitude;  /* ya, m */
	double yaw_amplitude;   /* psia, rad (E) */
	double surge_amplitude; /* xa, m (F) */
	double phase;           /* rad (E) */
	double omega;           /* rad/s (C-F) */
	double yaw_rate;        /* rad/s (H), + bow to starboard */
	double ramp;            /* s */
} pmm_synth_motion;

/* The mechanism's state at one instant: earth-fixed motion with its time
 * derivatives, and the ship-axis kinematics (pmm/kinematics.h). */
typedef struct pmm_synth_mech {
	double U, Ud;           /* carriage speed and its rate, m/s, m/s^2 */
	double y0, y0d;         /* sway position and velocity, m, m/s */
	double psi;             /* heading, rad */
	pmm_kin kin;            /* u v r, u. v. r., psi in ship axes */
} pmm_synth_mech;

/* Fills *out with the mechanism's state at time t (s). Returns PMM_OK or
 * PMM_EINVAL (NULL, unknown mode, speed <= 0, a dynamic mode with omega <= 0,
 * ramp < 0). */
int pmm_synth_mechanism_at(const pmm_synth_motion *m, double t, pmm_synth_mech *out);

/* The prime-system state of the model for a mechanism state: v' = v/U,
 * r' = r L/U, v.' = v. L/U^2, r.' = r. L^2/U^2, u.' = u. L/U^2 with U the
 * run's nominal carriage speed m->speed and L = lpp; u = (u_ship - U0)/U0;
 * d = rudder, n = eta. */
void pmm_synth_state(const pmm_synth_motion *m, const pmm_synth_mech *k, double lpp, double U0,
		     pmm_state *s);

/* Everything the force model needs besides the motion. The compiled model
 * is borrowed. ship: the particulars written to the campaign; iz is about the
 * origin (pmm_synth_ship_complete fills it from kzz and xg). */
typedef struct pmm_synth_setup {
	const pmm_model_compiled *model;
	pmm_ship ship;
	double U0;              /* the condition's approach speed for u, m/s */
	int include_inertia;    /* the log holds F_hydro - F_rb */
	double prop_rate;       /* n0: propeller rate at eta = 1 on the approach, rps; 0: no n channel */
	double noise[PMM_CH_COUNT];  /* Gaussian standard deviation per channel, SI */
	double offset[PMM_CH_COUNT]; /* zero offset per channel, SI */
} pmm_synth_setup;

/* Every logged channel at time t without noise or offsets, SI, indexed by
 * pmm_channel_id (time, speed, sway, yaw, rudder, propeller, eta, X, Y, N;
 * sway_velocity and yaw_rate are filled too). X, Y, N: the model's forces
 * dimensioned with 1/2 rho U^2 L^2 (L^3 for N), less the rigid-body forces
 * when include_inertia is set. Returns as pmm_synth_mechanism_at. */
int pmm_synth_sample_at(const pmm_synth_setup *s, const pmm_synth_motion *m, double t,
			double ch[PMM_CH_COUNT]);

/* One run in memory: n samples at t_i = i / rate (rate in Hz). ch[c] (for
 * each c with ch[c] != NULL) receives channel c with the zero offset and
 * Gaussian noise of the setup added (not to time). The noise comes from one
 * generator per channel, each seeded from seed and the channel's index, so
 * one seed always gives the same numbers and a channel's noise does not
 * change when another channel's level does. Returns PMM_OK or PMM_EINVAL. */
int pmm_synth_run(const pmm_synth_setup *s, const pmm_synth_motion *m, double rate, size_t n,
		  uint64_t seed, double *const ch[PMM_CH_COUNT]);

/* The seed of a run: a hash of the plan seed and the run id, so that runs
 * are independent and adding a run leaves the others' noise unchanged. */
uint64_t pmm_synth_run_seed(uint64_t plan_seed, const char *run_id);

/* Iz about the origin from the radius of gyration about G, as the campaign
 * reader computes it: iz = mass (kzz^2 + xg^2), unless iz > 0 is given. */
void pmm_synth_ship_complete(pmm_ship *ship);

/* ---- the test plan ---- */

#define PMM_SYNTH_LIST_MAX 64
#define PMM_SYNTH_GRID_MAX 32
#define PMM_SYNTH_DEPTH_MAX 16
#define PMM_SYNTH_TEXT_MAX 512

/* A list of values of one grid key, SI. */
typedef struct pmm_synth_list {
	size_t n;
	double v[PMM_SYNTH_LIST_MAX];
} pmm_synth_list;

/* How an amplitude list is given. */
enum pmm_synth_amp {
	PMM_SYNTH_AMP_NONE = 0,   /* not given */
	PMM_SYNTH_AMP_DIM = 1,    /* metres (sway, surge) or radians (yaw) */
	PMM_SYNTH_AMP_PRIME = 2   /* v'a, r'a or u'a (non-dimensional) */
};

/* How a rotating-arm grid gives its turn. */
enum pmm_synth_turn {
	PMM_SYNTH_TURN_NONE = 0,
	PMM_SYNTH_TURN_RATE = 1,   /* yaw_rate: r, rad/s */
	PMM_SYNTH_TURN_RADIUS = 2  /* radius: the arm's radius R to the model's origin, m
				    * (+ centre to starboard): r = U / R */
};

/* One grid of runs ([mode X] or [mode X NAME] section): the runs are the
 * Cartesian product of its lists. Empty lists take the defaults: speed the
 * plan speed, drift 0, rudder 0, eta 1, frequency the plan frequency,
 * phase 90 deg. */
typedef struct pmm_synth_grid {
	int mode;
	char name[PMM_NAME_MAX];
	pmm_synth_list speed, frequency, eta, rudder, drift, sway, yaw, surge, phase;
	int sway_kind, yaw_kind, surge_kind; /* enum pmm_synth_amp */
	pmm_synth_list turn;    /* H: yaw rates (rad/s) or arm radii (m), by turn_kind */
	int turn_kind;          /* enum pmm_synth_turn */
	long line;
} pmm_synth_grid;

/* The whole plan. A plain struct: build it in code (after
 * pmm_synth_plan_default) or read it from a file. */
typedef struct pmm_synth_plan {
	char name[PMM_NAME_MAX];
	char description[PMM_SYNTH_TEXT_MAX];
	char path[PMM_PATH_MAX];      /* the plan file, "" when built in code */
	pmm_ship ship;
	double cb;                    /* block coefficient for people, NAN if not given */
	char ship_note[PMM_SYNTH_TEXT_MAX];
	int all_depths;               /* every ahead condition of the model */
	pmm_synth_list depths;        /* else these h/T */
	double Fn;                    /* condition key; NAN: speed / sqrt(g lpp) */
	double speed;                 /* default carriage speed, m/s; NAN: the condition's U0 */
	double rate;                  /* sampling rate, Hz */
	double static_duration;       /* s */
	double frequency;             /* default omega, rad/s */
	double periods;               /* analysed periods per dynamic run */
	double transient_periods;     /* ramp, periods (also the campaign's skip_periods) */
	double tail_periods;          /* margin after the last analysed period */
	int include_inertia;          /* forces_include_inertia of the campaign */
	double prop_rate;             /* n0, rps; 0: no propeller channel */
	uint64_t seed;
	int digits;                   /* significant digits of logged values; 0: shortest exact */
	double noise[PMM_CH_COUNT];   /* SI standard deviations */
	double offset[PMM_CH_COUNT];  /* SI zero offsets */
	pmm_channel channel[PMM_CH_COUNT]; /* [channels] map; unmapped: default names, SI */
	char analysis[PMM_SYNTH_TEXT_MAX]; /* [analysis] lines copied to the campaign */
	int has_skip_periods;         /* [analysis] gave skip_periods */
	size_t ngrid;
	pmm_synth_grid grid[PMM_SYNTH_GRID_MAX];
} pmm_synth_plan;

/* Defaults (docs/synth.md): no ship (lpp 0: must be set), Fn and speed NAN,
 * rate 10 Hz, static_duration 20 s, frequency NAN, periods 3,
 * transient_periods 1, tail_periods 0.1, include_inertia 1, seed 1,
 * digits 0, no noise, no offsets, no grids. */
void pmm_synth_plan_default(pmm_synth_plan *p);

/* The physical quantity of a logged channel (pmm_channel_id): time, speed,
 * length, angle, propeller rate, force, moment, or none (eta). */
pmm_dimension pmm_synth_channel_dimension(int id);

/* Reads a plan file (INI). *out is a new plan owned by the caller (free()
 * it, or pmm_synth_plan_free). Errors with file, line and column: PMM_EIO,
 * PMM_EPARSE (syntax, unknown section or key, an unknown mode letter, a bad
 * number or unit, a key given twice), PMM_EDATA (missing or inconsistent
 * items: no ship length, no grids, a dynamic grid without amplitudes, a
 * dynamic grid without a frequency ...), PMM_ENOMEM. */
int pmm_synth_plan_read(const char *path, pmm_synth_plan **out, pmm_error *err);
void pmm_synth_plan_free(pmm_synth_plan *p);

/* Checks a plan built in code the way pmm_synth_plan_read checks a file. */
int pmm_synth_plan_check(const pmm_synth_plan *p, pmm_error *err);

/* Multiplies every noise standard deviation by factor (>= 0); offsets stay. */
int pmm_synth_plan_scale_noise(pmm_synth_plan *p, double factor);

/* ---- the campaign ---- */

/* What pmm_synth_write produced. */
typedef struct pmm_synth_summary {
	size_t nconditions;
	size_t nruns;
	size_t nsamples;
	size_t nbytes;          /* of the run logs */
} pmm_synth_summary;

/* One planned run: its id, condition, motion and sample count. */
typedef struct pmm_synth_planned {
	char id[PMM_NAME_MAX];
	double h_T, Fn;
	size_t condition;       /* index in the model: the ahead condition */
	size_t overlay;         /* propeller astern (eta < 0): the model's astern condition
				 * at the same h/T, compiled over the ahead one (Fn and U0
				 * are the astern condition's); else PMM_MODEL_NO_OVERLAY */
	pmm_synth_motion motion;
	size_t nsamples;
} pmm_synth_planned;

/* Expands the plan against the model: every run of every depth, in the order
 * they are written. *out (owned by the caller, free()) holds *n runs.
 * Runs with eta < 0 sail the model's astern condition of their depth over
 * the ahead one (at its U0 when the grid gives no speed).
 * Errors: PMM_ENOTFOUND (the model lacks a depth's condition, or the astern
 * condition a run with eta < 0 needs; err names it),
 * PMM_EDATA (no speed for a condition, too many samples), PMM_ENOMEM. */
int pmm_synth_expand(const pmm_model *model, const pmm_synth_plan *p, pmm_synth_planned **out,
		     size_t *n, pmm_error *err);

/* Writes the campaign to folder dir: campaign.ini, runs.csv and one log per
 * run in dir/runs, then reads campaign.ini back with pmm_campaign_read as a
 * check. model_label names the model in the files' comments (e.g. the model
 * file's base name; NULL: "model"); nothing else in the files depends on
 * paths, time or the machine, so one plan and seed always give the same
 * bytes. sum may be NULL.
 * The campaign is built in a new folder beside dir (.NAME.synth-PID.XXXXXX)
 * and put in dir's place by renaming (an atomic exchange with an existing
 * dir), so on any failure dir is as it was and the new folder is removed;
 * concurrent writes into one dir each put a complete campaign in place, the
 * last one stays. An existing dir may hold an earlier campaign (its logs are
 * replaced whole) and other regular files, which are carried over; a
 * sub-folder other than runs/, or anything but logs in runs/, is refused
 * (PMM_EDATA) before any work. Temporary folders of earlier writes whose
 * process is gone are removed. Errors: as pmm_synth_expand, PMM_EIO (a
 * write failed; err names the file), PMM_EDATA (the model's condition cannot
 * be compiled or evaluated). */
int pmm_synth_write(const pmm_model *model, const char *model_label, const pmm_synth_plan *p,
		    const char *dir, pmm_synth_summary *sum, pmm_error *err);

/* As pmm_synth_write; stop (may be NULL) is called with stop_user before
 * each run and before the swap: nonzero ends the write with PMM_EIO
 * ("interrupted"), dir unchanged and the temporary folder removed. A program
 * sets a flag in its SIGINT/SIGTERM handler and returns it here. */
int pmm_synth_write_until(const pmm_model *model, const char *model_label,
			  const pmm_synth_plan *p, const char *dir, int (*stop)(void *),
			  void *stop_user, pmm_synth_summary *sum, pmm_error *err);

#endif
