/* pmm/campaign.h: a PMM test campaign: the model's particulars, the channel
 * map of the run logs, the analysis settings and the list of runs, read from
 * an INI file (libinih) and optionally a runs CSV. The format is documented in
 * docs/campaign-format.md. All values are held in SI units (angles in
 * radians), whatever units the file used. */
#ifndef PMM_CAMPAIGN_H
#define PMM_CAMPAIGN_H

#include <pmm/error.h>
#include <pmm/mode.h>
#include <pmm/series.h>
#include <pmm/units.h>
#include <pmm/uncspec.h>
#include <stddef.h>

#define PMM_NAME_MAX 128
#define PMM_PATH_MAX 1024

/* The test modes (letters, names, steady or harmonic): pmm/mode.h. */

/* The model's particulars. Iz is about the origin of the ship axes
 * (midship, on the centreline), kg m^2. */
typedef struct pmm_ship {
	char name[PMM_NAME_MAX];
	double lpp, beam, draught;  /* m */
	double mass;                /* kg */
	double iz;                  /* kg m^2 about the origin */
	double kzz;                 /* radius of gyration about G, m (0 if Iz was given) */
	double xg;                  /* centre of gravity forward of the origin, m */
	double rho;                 /* water density, kg/m^3 (default 1000) */
	double scale;               /* full scale / model scale (e.g. 40) */
	int iz_assumed;             /* Iz came from an assumed radius of gyration */
	int xg_assumed;             /* xG was not given: 0 assumed */
} pmm_ship;

/* The channels a run log may hold. */
typedef enum pmm_channel_id {
	PMM_CH_TIME,        /* s */
	PMM_CH_SPEED,       /* carriage speed, m/s */
	PMM_CH_SWAY,        /* sway position of the model (earth-fixed, + to starboard), m */
	PMM_CH_SWAY_VEL,    /* sway velocity (earth-fixed), m/s, instead of the position */
	PMM_CH_YAW,         /* yaw angle, + bow to starboard, rad */
	PMM_CH_YAW_RATE,    /* yaw rate, rad/s, instead of the angle */
	PMM_CH_RUDDER,      /* rudder angle, rad; + trailing edge to port (Y > 0, N < 0: turns to port) */
	PMM_CH_PROPELLER,   /* propeller rate, rps */
	PMM_CH_ETA,         /* propulsion ratio eta, - */
	PMM_CH_X,           /* surge force, ship axes, + forward, N */
	PMM_CH_Y,           /* sway force, ship axes, + to starboard, N */
	PMM_CH_N,           /* yaw moment about the origin, + bow to starboard, N m */
	PMM_CH_COUNT
} pmm_channel_id;

/* The INI key of a channel ("time", "speed", "sway", ...; NULL out of range). */
const char *pmm_campaign_channel_key(pmm_channel_id id);
/* The physical quantity of a channel (its units). */
pmm_dimension pmm_campaign_channel_quantity(pmm_channel_id id);

/* Where a channel is found in a run log and how to convert it to SI:
 * value_SI = raw * factor, where factor = unit factor * user factor. */
typedef struct pmm_channel {
	int mapped;                  /* given in [channels]; else default names apply */
	char column[PMM_NAME_MAX];   /* header name in the run CSV, or "#N" (field N) */
	char unit[32];
	int unit_given;              /* the map named the unit (else a header unit may apply) */
	double factor;
	long line;                   /* line of the definition in the campaign file */
	/* a derived channel ([channels] Y = Y1 + Y2, N = 1.85*Y1 - 1.85*Y2):
	 * the sum of coef[k] times gauge term[k] (in SI: N, and m for the
	 * coefficients of a moment); nterm = 0 for a logged channel */
	int nterm;
	int term[8];
	double coef[8];
	char expr[PMM_NAME_MAX];
} pmm_channel;

/* A dynamometer gauge ([gauges] NAME = COLUMN UNIT [FACTOR]): a logged
 * force (or moment) that derived channels combine. */
#define PMM_GAUGE_MAX 8
typedef struct pmm_gauge {
	char name[32];
	char column[PMM_NAME_MAX];
	char unit[32];
	pmm_dimension q;             /* PMM_Q_FORCE or PMM_Q_MOMENT */
	double factor;               /* raw * factor = SI */
	long line;
} pmm_gauge;

/* Channel preprocessing ([preprocess], docs/campaign-format.md), applied
 * in this order after the conversion to SI: derived channels, offsets,
 * zero readings (X, Y, N), moment transfer. */
typedef struct pmm_preprocess {
	double offset[PMM_CH_COUNT]; /* SI, subtracted from every sample */
	double zero_t0, zero_t1;     /* zero_window: the means of X, Y, N over [t0, t1] s are
				      * subtracted; unset when zero_t1 <= zero_t0 */
	char zero[PMM_PATH_MAX];     /* a zero run's log: the means of its X, Y, N are
				      * subtracted; "" none */
	double dynamometer_x;        /* the dynamometer's moment reference, m forward of
				      * the origin: N = N_meas + x Y */
	double lowpass;              /* Hz, 0 off: zero-phase 2nd-order Butterworth, run
				      * forward and backward, on every channel but time */
	int decimate;                /* keep every k-th sample (0 or 1: off), after a
				      * low-pass at 0.4 fs/k unless lowpass is given */
} pmm_preprocess;

/* Analysis settings ([analysis]); defaults in docs/campaign-format.md. */
typedef struct pmm_analysis_opts {
	int harmonics;               /* K, highest harmonic fitted (default 3) */
	double skip_periods;         /* start-up transient skipped (default 1) */
	int whole_periods;           /* use whole periods only (default 1) */
	double frequency_search;     /* relative half-width of the omega search (0.1) */
	double max_frequency_error;  /* flag |omega/omega_nominal - 1| above (0.02) */
	double min_snr;              /* flag when first harmonic / noise is below (20) */
	double max_higher_share;     /* flag when harmonics >= 2 carry more (0.25) */
	double max_step_ratio;       /* a time step above this times the median is a gap (1.5) */
	double steady_skip;          /* steady runs: start of the window, s or fraction */
	int steady_skip_fraction;    /* steady_skip is a fraction of the record (default 0.1) */
	double max_trend;            /* steady runs: flag |trend| above this fraction (0.1) */
	double static_sway_tol;      /* static runs: max sway amplitude, m (0.005 Lpp) */
	double static_yaw_tol;       /* static runs: max yaw oscillation, rad (0.5 deg) */
} pmm_analysis_opts;

/* What a run's file holds (run key input, docs/campaign-format.md). */
enum {
	PMM_INPUT_LOG = 0,     /* a full time series */
	PMM_INPUT_CYCLE = 1,   /* one averaged (filtered) cycle at the nominal frequency */
	PMM_INPUT_FOURIER = 2  /* a table of Fourier coefficients per channel */
};

/* The means of a steady run given in a steady-force table instead of a log
 * (runs-list columns or [run ID] keys X, Y, N or X', Y', N', sd_X ...,
 * samples: docs/campaign-format.md, "Steady-force tables"). Index 0 X, 1 Y,
 * 2 N. */
typedef struct pmm_run_table {
	unsigned given;              /* bit k: force k given (dimensional or primed) */
	unsigned primed;             /* bit k: given primed (X'), else in SI (N, N m) */
	unsigned sd_given;           /* bit k: its standard deviation given */
	unsigned sd_unit;            /* bit k: the sd carried a unit of its own (private) */
	unsigned sd_primed;          /* bit k: the sd was given as sd_X' (private) */
	double force[3];             /* the mean: N, N, N m, or primed */
	double sd[3];                /* the standard deviation of the samples behind it, same kind */
	double unit[3];              /* the SI factor of the force's unit (private: an sd
				      * without a unit of its own takes it) */
	double samples;              /* the sample count behind each mean; 0: not given */
	long line, column;           /* where the run's first force was given */
} pmm_run_table;

/* A test condition (docs/campaign-format.md, "Test conditions"): a water
 * depth and a reference speed U0 whose runs are fitted together. Named in a
 * [condition NAME] section, or formed by the reader from the runs without
 * one: their depth and nominal speed within group_tolerance
 * (pmm/condition.h). */
typedef struct pmm_test_condition {
	char name[PMM_NAME_MAX];     /* the section's NAME; "" for a condition the reader formed */
	double h_T;                  /* water depth / draught */
	double speed;                /* U0, the reference speed, m/s */
	double propeller_rate;       /* n0, rps, the rate at U0 (eta = 1); NAN when not given */
	int pool;                    /* runs at other speeds enter through eta = (n/n0)(U0/U) */
	double Fn;                   /* the condition's key: U0 / sqrt(g Lpp), to 1e-4 */
	size_t nrun;                 /* its runs */
	long line;                   /* the line of its section (0: formed by the reader) */
} pmm_test_condition;

/* The tolerances of the condition rules ([conditions]). */
typedef struct pmm_condition_opts {
	double speed_tolerance;      /* |U/U_nominal - 1| above it is an error (default 0.02) */
	double group_tolerance;      /* runs without a condition are grouped by nominal speed
				      * within it, relative (default 0.01) */
} pmm_condition_opts;

/* One run of the test programme. Nominal values from the campaign. */
typedef struct pmm_run {
	char id[PMM_NAME_MAX];
	char file[PMM_PATH_MAX];     /* resolved path of the run log */
	int mode;                    /* 'A'..'H' (pmm/mode.h) */
	double h_T;                  /* water depth / draught */
	double speed;                /* nominal carriage speed, m/s */
	double drift;                /* drift angle beta, rad (static or mean) */
	double rudder;               /* rudder angle, rad */
	double eta;                  /* propulsion ratio */
	double propeller_rate;       /* nominal propeller rate n, rps (NAN: not given); a logged
				      * propeller channel overrides it */
	char condition[PMM_NAME_MAX]; /* the [condition NAME] it belongs to ("": grouped) */
	size_t cond;                 /* its condition: an index into pmm_campaign.cond */
	int eta_given;               /* the run gave eta itself (private) */
	double sway_amplitude;       /* m */
	double yaw_amplitude;        /* rad */
	double surge_amplitude;      /* m */
	double omega;                /* nominal angular frequency, rad/s */
	double yaw_rate;             /* nominal yaw rate r of a rotating-arm run (H), rad/s,
				      * + bow to starboard: the key yaw_rate, or speed / radius */
	double radius;               /* the key radius (m, + centre to starboard), 0 when not
				      * given (private: read into yaw_rate) */
	char repeat[PMM_NAME_MAX];   /* a repeat group the runs list marks ("": none; pmm/repeats.h) */
	char source[PMM_PATH_MAX];   /* the file that defined the run */
	long line;                   /* and its line */
	pmm_series_format logs;      /* the layout of its log: [logs], then the run's own keys */
	unsigned logs_set;           /* bits of the layout keys the run set itself (private) */
	int input;                   /* PMM_INPUT_LOG, _CYCLE or _FOURIER (dynamic runs only) */
	pmm_preprocess pre;          /* [preprocess], with the run's own zero_window / zero */
	int zero_set;                /* the run gave zero_window or zero itself (private) */
	pmm_run_table table;         /* a steady run given by its means: table.given != 0, no file */
} pmm_run;

typedef struct pmm_campaign {
	char path[PMM_PATH_MAX];
	char dir[PMM_PATH_MAX];      /* folder of the campaign file: relative paths start here */
	char name[PMM_NAME_MAX];
	pmm_ship ship;
	pmm_channel channel[PMM_CH_COUNT];
	int forces_include_inertia;  /* the dynamometer sits between mechanism and model */
	int remove_inertia;          /* subtract the model's inertia from the forces */
	pmm_analysis_opts analysis;
	pmm_series_format logs;      /* [logs]: the layout of the run logs */
	pmm_gauge gauge[PMM_GAUGE_MAX];
	int ngauge;
	pmm_preprocess pre;          /* [preprocess] */
	size_t nrun;
	pmm_run *run;
	pmm_unc_spec uncertainty;    /* [uncertainty] (pmm/uncspec.h); present = 0 without one */
	pmm_condition_opts conditions; /* [conditions] */
	size_t ncond;                /* the test conditions: the named ones in file order, then */
	pmm_test_condition *cond;    /* those the reader formed (pmm_campaign_conditions_form) */
} pmm_campaign;

/* Reads a campaign file (and the runs CSV it names). On success *out is a new
 * campaign owned by the caller (pmm_campaign_free). Errors: PMM_EIO,
 * PMM_EPARSE (syntax, unknown section or key, bad number, unknown unit or
 * mode), PMM_EDATA (missing or inconsistent particulars, no runs, duplicate
 * run ids), with file, line and column in err. */
int pmm_campaign_read(const char *path, pmm_campaign **out, pmm_error *err);

void pmm_campaign_free(pmm_campaign *c);

/* Non-zero when run r is given by its means in a steady-force table (no log). */
int pmm_run_is_table(const pmm_run *r);

/* Looks a run up by id; NULL if absent. */
const pmm_run *pmm_campaign_find_run(const pmm_campaign *c, const char *id);

/* Default analysis settings for a model of length lpp. */
void pmm_campaign_analysis_default(pmm_analysis_opts *a, double lpp);

/* ---- test conditions (docs/campaign-format.md, "Test conditions"; the
 * rules on analysed runs are pmm/condition.h's) ---- */

#define PMM_CONDITION_SPEED_TOLERANCE 0.02
#define PMM_CONDITION_GROUP_TOLERANCE 0.01

/* Sets the default tolerances. */
void pmm_campaign_conditions_default(pmm_condition_opts *o);

/* Forms the conditions of campaign c (pmm_campaign_read calls it once the
 * runs are read): checks the named conditions (c->cond[0..c->ncond)), puts
 * every run in one (runs of a named condition take its h_T and speed when
 * they give none), appends the conditions formed from the other runs, and
 * sets each run's cond. Runs without a positive speed or h_T > 1 are left
 * for the campaign's own checks. Errors (PMM_EDATA, with file and line): an
 * unknown condition name, a run whose depth or speed contradicts its named
 * condition (speed: unless pool = yes), pool = yes without a propeller_rate,
 * two conditions with one key, a run giving both eta and propeller_rate in a
 * condition with n0. */
int pmm_campaign_conditions_form(pmm_campaign *c, pmm_error *err);

/* The condition of campaign c keyed (h_T, fn), or NULL. */
const pmm_test_condition *pmm_campaign_condition_find(const pmm_campaign *c, double h_T, double fn);

/* The condition's name for messages and titles: "NAME (h/T 1.5, Fn 0.0655)"
 * for a named condition, "h/T 1.5 Fn 0.0655" for one the reader formed (c
 * may be NULL). Returns buf. */
char *pmm_campaign_condition_label(const pmm_campaign *c, double h_T, double fn, char *buf, size_t size);

#endif
