/* pmm/mc.h: how sure is the prediction? Monte Carlo propagation of the
 * uncertainty of a campaign fit into the manoeuvres it predicts.
 *
 * A draw source turns a draw index into one coefficient vector of a fitted
 * condition, either
 * - from the fitted estimates and their covariance (s^2 (X'X)^-1 of each
 *   equation's stage, a multivariate normal per stage), or
 * - by bootstrap over runs: the condition's runs are resampled with
 *   replacement within each test mode (one resample shared by X, Y and N,
 *   so the equations keep the correlation of their common runs), and every
 *   stage is refitted on the chosen terms; in the sequential procedure the
 *   dynamic stage subtracts the static terms at their *resampled* values, so
 *   the static uncertainty reaches the dynamic coefficients.
 * The engine then sails each manoeuvre with each draw and reports the
 * distribution of every measure (mean, SD, 2.5 % and 97.5 % points). Draws
 * whose simulation diverges, whose mass matrix is unusable, or whose
 * bootstrap refit is singular are counted and reported, never dropped
 * silently.
 *
 * Determinism: draw i uses its own random stream, a function of (seed, i)
 * only, and its results go to slot i; the summaries are computed in draw
 * order after all draws. So the numbers do not depend on the number of
 * threads or on how the draws were shared out.
 *
 * Threads: POSIX threads; the calling thread is worker 0 and the only one
 * that calls the progress callback. The library prints nothing.
 * docs/uncertainty.md has the method, the conventions and the results. */
#ifndef PMM_MC_H
#define PMM_MC_H

#include <pmm/campaignfit.h>
#include <pmm/parallel.h>
#include <pmm/sim.h>
#include <stdint.h>

enum pmm_mc_method {
	PMM_MC_COVARIANCE = 0, /* multivariate normal from estimates and covariance */
	PMM_MC_BOOTSTRAP = 1,  /* resampling runs within each mode, refitting */
	PMM_MC_METHOD_COUNT
};
/* "covariance", "bootstrap": _parse gives the method (-1 if unknown), _name
 * the name (NULL out of range). */
int pmm_mc_method_parse(const char *s);
const char *pmm_mc_method_name(int method);

#define PMM_MC_DEFAULT_DRAWS 1000
#define PMM_MC_MAX_THREADS PMM_MAX_THREADS
#define PMM_MC_MAX_MANOEUVRES 8
/* draws per work unit handed to a thread */
#define PMM_MC_CHUNK 16

/* ---- draw sources ---- */

typedef struct pmm_mc_source pmm_mc_source;

/* A covariance source for condition cond (index into fit->cond) of fit.
 * Every stage's chosen, estimable coefficients enter with their covariance
 * s^2 cov_unscaled. In the sequential procedure the dynamic stage was fitted
 * with the static terms held at their estimates, so a draw of the static
 * coefficients moves the dynamic ones by -G (b_S* - b_S), G = (X'X)^-1 X'H
 * with H the static terms on the dynamic rows (from fit->run): the static
 * stage's uncertainty is carried into the dynamic stage, as the bootstrap
 * carries it. *out is the caller's (pmm_mc_source_free). Codes: PMM_EINVAL,
 * PMM_EDATA (a saturated stage: no residual scatter, no covariance),
 * PMM_ESINGULAR (a dynamic stage collinear on its rows), PMM_ENOMEM. The fit
 * must outlive nothing: the source copies what it needs. */
int pmm_mc_source_covariance(const pmm_campaign_fit *fit, size_t cond,
			     pmm_mc_source **out, pmm_error *err);

/* A bootstrap source for condition cond of fit, which must be the fit of
 * campaign c (its run analysis, fit->run, rebuilds for the sequential
 * procedure the static terms on the dynamic rows; a fit of another campaign
 * is refused). A mode with a single run is in every resample as it is
 * (pmm_mc_source_note says so). Codes: PMM_EINVAL, PMM_ENOMEM. */
int pmm_mc_source_bootstrap(const pmm_campaign *c, const pmm_campaign_fit *fit,
			    size_t cond, pmm_mc_source **out, pmm_error *err);

void pmm_mc_source_free(pmm_mc_source *s);

int pmm_mc_source_method(const pmm_mc_source *s);
/* What the draws leave out (e.g. modes with a single run), "" if nothing;
 * borrowed. */
const char *pmm_mc_source_note(const pmm_mc_source *s);
/* Number of coefficients a draw gives. */
size_t pmm_mc_source_ncoef(const pmm_mc_source *s);
/* Coefficient k: its equation, term, nominal (fitted) value and standard
 * error. Codes: PMM_OK, PMM_EINVAL (k out of range). */
int pmm_mc_source_coef(const pmm_mc_source *s, size_t k, int *eq,
		       pmm_term *term, double *value, double *se);
/* The model and its condition index that the source's coefficients belong
 * to (borrowed from the fit's model copy the source holds). */
const pmm_model *pmm_mc_source_model(const pmm_mc_source *s, size_t *cond);
/* Multiplies the covariance by factor (> 0) for later draws: a tool for
 * checking linearity (the delta method holds as factor -> 0). Covariance
 * sources only; PMM_EINVAL otherwise. */
int pmm_mc_source_scale(pmm_mc_source *s, double factor);

/* Replaces the covariance of a covariance source by cov (ncoef x ncoef, row
 * major, in pmm_mc_source_coef's order), e.g. the combined measurement
 * covariance of pmm/uncertainty.h: later draws are value + L z with L L' =
 * cov (Cholesky, or the symmetric square root when cov is only
 * semi-definite); pmm_mc_source_scale still applies. Codes: PMM_EINVAL (not
 * a covariance source), PMM_ENOMEM, PMM_EFAILED. */
int pmm_mc_source_set_covariance(pmm_mc_source *s, const double *cov);

/* Draw i of the stream of seed: coef[0..ncoef). Thread-safe (the source is
 * read only). Codes: PMM_OK; PMM_ESINGULAR (a bootstrap resample left a
 * stage rank deficient: no draw); PMM_ENOMEM. */
int pmm_mc_source_draw(const pmm_mc_source *s, uint64_t seed, uint64_t i,
		       double *coef);

/* The covariance of the source's coefficients (ncoef x ncoef, row major),
 * as the draws use it (scale included): block diagonal by equation, with
 * the static-dynamic cross blocks of a sequential fit (-G S_S) and the
 * dynamic blocks S_D + G S_S G'. Covariance sources only (PMM_EINVAL
 * otherwise). */
int pmm_mc_source_covariance_matrix(const pmm_mc_source *s, double *cov);

/* ---- random streams ---- */

/* A small counter-seeded generator (xoshiro256** seeded by splitmix64 of
 * (seed, stream)); plain struct, no hidden state. */
typedef struct pmm_mc_rng {
	uint64_t s[4];
	double spare;
	int have_spare;
} pmm_mc_rng;

void pmm_mc_rng_init(pmm_mc_rng *r, uint64_t seed, uint64_t stream);
uint64_t pmm_mc_rng_next(pmm_mc_rng *r);
/* Uniform on [0, 1) with 53 random bits. */
double pmm_mc_rng_uniform(pmm_mc_rng *r);
/* Uniform integer in [0, n), n > 0, without modulo bias. */
uint64_t pmm_mc_rng_below(pmm_mc_rng *r, uint64_t n);
/* Standard normal (Marsaglia's polar method). */
double pmm_mc_rng_normal(pmm_mc_rng *r);

/* ---- summaries ---- */

typedef struct pmm_mc_stat {
	const char *name, *unit; /* static strings of the simulator */
	int length;              /* 1: a length in m (reports add ship lengths) */
	double nominal;          /* with the fitted coefficients */
	double mean, sd;         /* over the draws that gave a value */
	double q025, q975;       /* 2.5 % and 97.5 % points (R's type 7) */
	double min, max;
	size_t n;                /* draws that gave a value */
} pmm_mc_stat;

/* Mean, SD (n - 1), 2.5 % and 97.5 % points (linear interpolation between
 * order statistics, R's type 7), min and max of the finite values among
 * x[0], x[stride], ... (n of them); work holds n doubles. The name, unit,
 * length and nominal fields are left alone. */
void pmm_mc_summarise(const double *x, size_t n, size_t stride, double *work,
		      pmm_mc_stat *st);

/* ---- the engine ---- */

/* Called from the calling thread with the number of draws done; a nonzero
 * return stops the run (PMM_EFAILED, "stopped by the caller"). */
typedef int (*pmm_mc_progress_fn)(void *user, size_t done, size_t total);

typedef struct pmm_mc_opts {
	size_t ndraws;        /* default PMM_MC_DEFAULT_DRAWS */
	uint64_t seed;
	int nthreads;         /* 1..PMM_MC_MAX_THREADS; 0 means 1 */
	pmm_sim_config cfg;   /* how each manoeuvre is integrated */
	size_t nman;          /* 1..PMM_MC_MAX_MANOEUVRES */
	pmm_sim_manoeuvre man[PMM_MC_MAX_MANOEUVRES];
	pmm_mc_progress_fn progress;
	void *user;
	int keep_values;      /* 1: keep every draw's measures in the result */
} pmm_mc_opts;

/* Defaults: 1000 draws, seed 1, one thread, pmm_sim_config_default, the
 * 35 deg starboard turning circle and the 20/20 zig-zag. */
void pmm_mc_default(pmm_mc_opts *o);

/* Outcome of one manoeuvre over all draws. */
typedef struct pmm_mc_manoeuvre {
	pmm_sim_manoeuvre man;
	int nominal_status;        /* the fitted model's run */
	char nominal_message[256];
	size_t n_ok;               /* draws that completed the manoeuvre */
	size_t n_diverged;         /* PMM_EDIVERGE */
	size_t n_failed;           /* PMM_EFAILED or another simulator error */
	char first_problem[300];   /* the lowest-numbered bad draw and its message */
	/* the tested range (pmm/sim.h): range_checked 0 when the model records
	 * none; the nominal run's warnings; completed draws that left it, and
	 * the lowest-numbered one's first warning */
	int range_checked;
	size_t nominal_nrange;
	pmm_sim_range_warning nominal_range[PMM_RANGE_COUNT];
	size_t n_outside;
	char first_outside[400];
	size_t nmeasure;
	pmm_mc_stat stat[PMM_SIM_MAX_MEASURES]; /* the nominal run's measures */
	double *values;            /* keep_values: ndraws x nmeasure, NaN absent */
} pmm_mc_manoeuvre;

typedef struct pmm_mc_result {
	size_t ndraws;
	int method;
	double L;                  /* ship length of the runs, m */
	size_t n_nodraw;           /* bootstrap: singular resample, no coefficients */
	size_t n_invalid;          /* the drawn model has an unusable mass matrix */
	size_t nman;
	pmm_mc_manoeuvre man[PMM_MC_MAX_MANOEUVRES];
} pmm_mc_result;

/* Draws o->ndraws coefficient vectors from src, sails every manoeuvre of o
 * with each (on the source's condition, other coefficients and the mass
 * properties as in the model) and summarises. *out is the caller's
 * (pmm_mc_result_free). Codes: PMM_EINVAL, PMM_ERANGE (bad options), the
 * nominal model's own errors (PMM_EDATA: it cannot be simulated; err says
 * why), PMM_ENOMEM, PMM_EFAILED (a thread could not start, or the progress
 * callback stopped the run). A diverging nominal run is not an error: its
 * status is in the manoeuvre's nominal_status. */
int pmm_mc_run(const pmm_mc_source *src, const pmm_mc_opts *o,
	       pmm_mc_result **out, pmm_error *err);
void pmm_mc_result_free(pmm_mc_result *r);

/* The generic engine behind pmm_mc_run, for any measure: fn(user, coef, out)
 * maps one coefficient vector to nout values (NaN: none) and returns PMM_OK
 * or a code; it must be safe to call from several threads at once with
 * different out. values (ndraws x nout) and status (ndraws; may be NULL)
 * receive every draw's outcome; a draw the source could not make has
 * status PMM_ESINGULAR and NaN values. Uses o->ndraws, seed, nthreads,
 * progress. */
typedef int (*pmm_mc_fn)(void *user, const double *coef, double *out);
int pmm_mc_run_fn(const pmm_mc_source *src, const pmm_mc_opts *o, pmm_mc_fn fn,
		  void *user, size_t nout, double *values, int *status);

#endif
