/* pmm/analysis.h: the analysis of one PMM run: steady means (modes A, B) or
 * first-harmonic in-phase and out-of-phase components (modes C-F) of X', Y',
 * N' in the prime system, with the run's kinematic amplitudes and a verdict
 * on its quality.
 *
 * Conventions (docs/harmonics.md):
 * - Prime system: X' = X / (1/2 rho U^2 L^2), N' = N / (1/2 rho U^2 L^3),
 *   v' = v/U, r' = r L/U, v.' = v. L/U^2, r.' = r. L^2/U^2, with U the mean
 *   carriage speed of the analysis window and L = Lpp.
 * - Phase reference: the measured motion, not the command. Sway (C) and surge
 *   (F): the time origin makes the measured displacement a pure sine,
 *   y0 = y0a sin(w t); then F(t) = F0 + A cos(w t) + B sin(w t), with
 *   B = in-phase, A = out-of-phase (the paper's eq. 2). Yaw (D, E): the origin
 *   makes the yaw angle a pure cosine, psi = psi_a cos(w t) + psi_0; then
 *   F(t) = F0 + A sin(w t) + B cos(w t), B = in-phase, A = out-of-phase (eq. 3).
 * - Forces are hydrodynamic when the inertia was removed (inertia_removed);
 *   otherwise they include the model's inertia, and the output says so. */
#ifndef PMM_ANALYSIS_H
#define PMM_ANALYSIS_H

#include <pmm/campaign.h>
#include <pmm/harmonics.h>
#include <pmm/kinematics.h>
#include <pmm/model.h>
#include <pmm/parallel.h>
#include <pmm/term.h>

/* Quality flags of a run (bits). A flagged run is reported, not dropped:
 * later stages leave flagged runs out and say so. */
enum {
	PMM_FLAG_FREQUENCY = 1 << 0,  /* measured frequency far from the nominal */
	PMM_FLAG_SNR = 1 << 1,        /* first harmonic of Y' or N' (X' in surge) not determined:
				       * amplitude / standard error of the estimate < min_snr */
	PMM_FLAG_HARMONICS = 1 << 2,  /* large share of higher harmonics in Y' or N' */
	PMM_FLAG_TREND = 1 << 3,      /* steady run: the window has a trend */
	PMM_FLAG_AMPLITUDE = 1 << 4,  /* measured motion amplitude differs from the nominal by > 10 % */
	PMM_FLAG_IRREGULAR = 1 << 5,  /* sampling steps vary by more than 1 % */
	PMM_FLAG_SHORT = 1 << 6,      /* fewer than 2 periods (dynamic) analysed */
	PMM_FLAG_MODE = 1 << 7,       /* the motion looks like another dynamic mode */
	PMM_FLAG_SPIKE = 1 << 8,      /* a force channel (X, Y, N) or the rudder channel has a
				       * spike: a residual beyond 10 robust sd (docs/harmonics.md) */
	PMM_FLAG_DEAD = 1 << 9,       /* a force channel the mode predicts is 0 throughout, or
				       * frozen at one value (a dead or stuck dynamometer) */
	PMM_FLAG_NONFINITE = 1 << 10  /* a statistic of X', Y' or N' is not finite (an overflowing
				       * force: 1e308 gives an infinite sd) */
};

/* Writes the names of the set flags ("frequency|snr") into buf, or "ok". */
char *pmm_analysis_flags_text(unsigned flags, char *buf, size_t size);

/* One force or moment coefficient of a run, prime system. For steady runs
 * in = out = 0 and sd is the standard deviation over the window; for dynamic
 * runs mean/in/out are the harmonic components and sd the residual RMS. */
typedef struct pmm_component {
	double mean, in, out;
	double se_mean, se_in, se_out;
	double sd;
	double higher_share;
	double snr;          /* per sample: amplitude / (sqrt 2 residual RMS) */
	double snr_estimate; /* first-harmonic amplitude / its standard error: the verdict */
	double trend;        /* steady: change over the window / max(|mean|, sd) */
	int trend_significant; /* steady: the change exceeds 3 of its standard errors */
} pmm_component;

typedef struct pmm_run_result {
	char id[PMM_NAME_MAX];
	int mode;
	double h_T;
	size_t cond;         /* its test condition: an index into the campaign's cond */
	double cond_h_t, cond_fn; /* the condition's key (pmm/condition.h); cond_fn = 0: none */
	double U;            /* mean carriage speed, m/s */
	double Fn;           /* Froude number U / sqrt(g Lpp) */
	size_t nsamples;     /* in the file */
	size_t nused;        /* in the analysis window */
	double t0, t1;       /* window, s */
	double periods;      /* dynamic: periods analysed */
	double omega_nominal, omega; /* rad/s; omega is measured (dynamic) */
	double omega_prime;  /* omega L / U */
	double beta;         /* mean drift angle, rad (from the yaw channel or nominal) */
	double delta;        /* mean rudder angle, rad */
	double eta;          /* mean propulsion ratio; (n/n0)(U0/U) in a condition with n0 */
	double prop_rate;    /* mean propeller rate, rps (the nominal without a channel; NAN: none) */
	/* measured motion amplitudes */
	double sway_amp;     /* m */
	double yaw_amp;      /* rad */
	double surge_amp;    /* m */
	double sway_phase;   /* combined mode: phase of sway ahead of yaw, rad */
	/* prime-system amplitudes of the kinematics */
	double v_amp, vdot_amp, r_amp, rdot_amp, u_amp, udot_amp;
	pmm_component X, Y, N;
	/* the full Fourier fits of X', Y', N' (prime) about the reference origin */
	pmm_fourier fx, fy, fn_;
	/* the fitted motion, with the same time origin as fx, fy, fn_ (dynamic
	 * runs); steady runs hold constants. With lpp it rebuilds the state of
	 * any instant of the cycle (lib/design.c). */
	pmm_motion motion;
	double lpp;          /* m */
	double rho;          /* kg/m^3 */
	int inertia_removed;
	int inertia_included; /* the forces (as output) still include the inertia */
	unsigned flags;
	double jitter;       /* max |dt - median dt| / median dt */
	char note[512];      /* how the log was read, for people (a header name
			      * matched ignoring case...); "" when nothing to say */
	char quality[512];   /* why the channel checks flagged the run (spike, dead,
			      * nonfinite): the channel, the time, the values; "" when none */
} pmm_run_result;

/* Analyses run r of campaign c: reads its log, checks it, and fills *out.
 * Errors (bad input, exit code 2 in the CLI): the log's own errors (see
 * pmm_series_read), time stamps not increasing, gaps in the sampling, a
 * missing channel, a motion that does not match the declared mode, too short
 * a record. err says file, line and what was expected. */
int pmm_analysis_run(const pmm_campaign *c, const pmm_run *r, pmm_run_result *out,
		    pmm_error *err);

#define PMM_RUN_NOT_ANALYSED 1

/* Several runs of a campaign analysed at once, on POSIX threads: the runs
 * are independent, so the results are those of pmm_analysis_run run by run,
 * bit for bit, whatever the number of threads. */
typedef struct pmm_run_batch {
	const unsigned char *want; /* NULL: every run; else want[i] != 0 selects run i */
	int nthreads;              /* 1..PMM_MAX_THREADS (pmm/parallel.h); < 1 means 1 */
	int keep_going;            /* 0: stop at the first failing run, in run order */
	pmm_run_result *res;       /* c->nrun slots: res[i] is run i's result */
	int *status;               /* optional, c->nrun: PMM_OK, the failure's code
				    * (negative), or PMM_RUN_NOT_ANALYSED */
	pmm_error *errs;           /* optional, c->nrun: errs[i] is failed run i's error */
} pmm_run_batch;

/* Analyses the selected runs of c into b->res. Returns PMM_OK, or the code
 * of the first failing run in run order with its error in *err. Without
 * keep_going the batch stops as a serial loop would: every selected run
 * before the first failing one is analysed, later ones may not be (status
 * PMM_RUN_NOT_ANALYSED). PMM_ENOMEM and PMM_ERANGE (too many threads) are the batch's own. */
int pmm_analysis_runs(const pmm_campaign *c, pmm_run_batch *b, pmm_error *err);

/* Called for every sample of the analysis window with its time (s), its
 * prime-system state (pmm_kinematics_state's convention; kinematics from the
 * fitted motion) and the logged X', Y', N' of that sample (inertia removed
 * when the campaign says so). */
typedef void (*pmm_sample_fn)(void *user, double t, const pmm_state *s, const double f[3]);

/* pmm_analysis_run, and then fn for every sample of the window. */
int pmm_analysis_run_samples(const pmm_campaign *c, const pmm_run *r, pmm_run_result *out,
			    pmm_sample_fn fn, void *user, pmm_error *err);

/* ---- a run analysed again with perturbed inputs (the uncertainty's
 * propagation, lib/uncertainty.c) ---- */

/* A run's channels read once, in SI (opaque; pmm_analysis_log_free). */
typedef struct pmm_run_log pmm_run_log;

int pmm_analysis_log_read(const pmm_campaign *c, const pmm_run *r, pmm_run_log **out, pmm_error *err);
void pmm_analysis_log_free(pmm_run_log *l);

/* Errors laid on a run's inputs. Zero-initialised: none. */
typedef struct pmm_run_perturbation {
	double gain[PMM_CH_COUNT];   /* channel values (SI) times 1 + gain, ... */
	double offset[PMM_CH_COUNT]; /* ... plus offset (SI); speed, yaw (drift) and rudder also
				      * move the run's nominal value used without the channel */
	double motion_gain[3];       /* sway, yaw, surge: the fitted motion's oscillation (harmonics
				      * 1..K, not its mean) times 1 + gain */
	double force_delay;          /* s: the force samples belong to the times t + delay, later
				      * than the motion samples logged beside them */
	double omega;                /* > 0: the measured frequency, not searched again (the search
				      * does not see a gain, an offset or a delay) */
} pmm_run_perturbation;

/* pmm_analysis_run on the channels of log (read from run r of c), with the
 * perturbation p laid on them (NULL: none; then the result equals
 * pmm_analysis_run's bit for bit). The log is read only: threads may share it. */
int pmm_analysis_run_log(const pmm_campaign *c, const pmm_run *r, const pmm_run_log *log,
			const pmm_run_perturbation *p, pmm_run_result *out, pmm_error *err);

/* The test condition of a run and the runs of a condition: pmm/condition.h. */

/* Linear derivatives from pure sway and pure yaw (the quick look): per
 * condition (its key (h/T, Fn), pmm/condition.h) the least-squares slope
 * through the origin of the components against the amplitudes:
 *   pure sway (C):  Y'v = out / v'a,   Y'v. = -in / v.'a   (N likewise)
 *   pure yaw (D, zero drift): Y'r = -out / r'a, Y'r. = -in / r.'a
 * When the forces include the inertia the values are Y'v. - m', Y'r - m',
 * N'r. - I'z etc.; `inertia_included` says so. Runs with flags are skipped. */
typedef struct pmm_linear {
	double h_T, Fn;
	int nsway, nyaw;
	double yv, yvd, nv, nvd;  /* NAN when no pure-sway run */
	double yr, yrd, nr, nrd;  /* NAN when no pure-yaw run */
	int inertia_included;
} pmm_linear;

/* Fills lin[0..*nlin) (at most maxlin conditions) from results res[0..n). */
int pmm_analysis_quicklook(const pmm_run_result *res, size_t n, pmm_linear *lin, size_t maxlin,
			 size_t *nlin);

#endif
