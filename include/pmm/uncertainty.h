/* pmm/uncertainty.h: the uncertainty of every derivative of a campaign fit
 * and of every run's harmonic components, the way towing tanks report it
 * (ISO GUM; ITTC 7.5-02-06-04 for captive tests): the contribution of each
 * input stated in the campaign's [uncertainty] section (pmm/uncspec.h), the
 * bias part (inputs common to all runs, type B) and the precision part
 * (type A: repeat runs where the campaign has them, else the regression's
 * scatter), combined and expanded (k = 2).
 *
 * Method (docs/uncertainty.md §4):
 * - linear (GUM 5.1): each input is moved by +-u through the whole pipeline
 *   (every affected run analysed again from its log, every stage refitted on
 *   its chosen terms): c_i u_i = (b(x + u_i) - b(x - u_i)) / 2;
 * - Monte Carlo (GUM Supplement 1): the bias inputs drawn from their
 *   distributions, the pipeline run once per draw, the precision added as a
 *   normal draw; the standard deviation and the 2.5 and 97.5 % points of the
 *   draws are reported beside the linear result.
 * Threads: POSIX threads; the numbers do not depend on their number. */
#ifndef PMM_UNCERTAINTY_H
#define PMM_UNCERTAINTY_H

#include <pmm/campaignfit.h>
#include <pmm/mc.h>
#include <pmm/uncspec.h>
#include <stdint.h>

enum pmm_unc_precision {
	PMM_UNC_PREC_REGRESSION = 0, /* s^2 (X'X)^-1 of each stage, carried through the procedure */
	PMM_UNC_PREC_REPEATS = 1     /* rows of modes with repeats take the repeats' pooled variance */
};

typedef struct pmm_unc_opts {
	size_t ndraws;          /* Monte Carlo draws; 0: the linear method only (default 1000) */
	uint64_t seed;          /* default 1 */
	int nthreads;           /* 1..PMM_MAX_THREADS (default 1) */
	double k;               /* coverage factor (default 2) */
	pmm_mc_progress_fn progress; /* from the calling thread, as in pmm_mc_run */
	void *user;
} pmm_unc_opts;

void pmm_unc_opts_default(pmm_unc_opts *o);

/* Per-run harmonic components, in this order: X' mean, in, out, Y' ..., N' ... */
#define PMM_UNC_NCOMP 9

/* One derivative. */
typedef struct pmm_unc_coef {
	size_t cond;              /* index into the fit's conditions */
	int eq;
	char stage[16];
	pmm_term term;
	double value;             /* the fitted value */
	double fit_se;            /* the fit's own standard error */
	double contrib[PMM_UNC_COUNT]; /* |c_i| u_i; per-run inputs: sqrt(sum over runs) */
	double bias;              /* root sum of squares of the inputs common to all runs */
	double per_run;           /* the same for the inputs independent per run (type B; they show
				   * in the scatter, so the precision holds them: not added again) */
	double precision;         /* type A */
	double u;                 /* combined standard uncertainty sqrt(bias^2 + precision^2) */
	double U;                 /* expanded, k u */
	pmm_mc_stat mc;           /* Monte Carlo: mean, sd, 2.5/97.5 % points (n = 0: no draws) */
} pmm_unc_coef;

/* One run's harmonic components. */
typedef struct pmm_unc_run {
	size_t run;               /* run index in the campaign */
	double value[PMM_UNC_NCOMP];
	double contrib[PMM_UNC_NCOMP][PMM_UNC_COUNT]; /* |c_i| u_i */
	double bias[PMM_UNC_NCOMP];      /* the stated inputs, root sum of squares */
	double precision[PMM_UNC_NCOMP]; /* the harmonic fit's standard error, or the repeats' SD */
	double u[PMM_UNC_NCOMP];
} pmm_unc_run;

typedef struct pmm_unc_result {
	pmm_campaign_fit *fit;    /* owned: the nominal fit */
	pmm_unc_spec spec;        /* the inputs as used */
	int precision_method;     /* PMM_UNC_PREC_* */
	size_t nrepeat_groups;    /* repeat groups among the fitted runs */
	double k;
	double rho;               /* the density the fit used */
	double rho_table;         /* the ITTC table's at the water temperature (NAN: none given) */
	double drho_dt;
	double u_rho;             /* from the water temperature */
	size_t ncoef;
	pmm_unc_coef *coef;
	size_t nrun;
	pmm_unc_run *run;         /* the fitted runs */
	size_t ndraws, n_failed;  /* Monte Carlo: draws, draws whose pipeline failed */
	char first_failure[300];
	/* per condition: the combined covariance of its coefficients (those of
	 * pmm_mc_source_coef's order, bias + precision) */
	size_t ncond;
	size_t *cond_first, *cond_n; /* coef[cond_first[k] .. + cond_n[k]) */
	double **cov;             /* cond_n[k]^2, row major; NULL for a condition without coefficients */
	char note[600];
} pmm_unc_result;

/* The uncertainty of campaign c's fit (options fo) under the inputs spec
 * (NULL: c->uncertainty). *out is the caller's (pmm_unc_result_free).
 * Codes: those of pmm_campaign_fit_run, PMM_EDATA (an input that cannot
 * apply, a perturbed run the analysis refuses: err names the run and input),
 * PMM_ENOMEM, PMM_EFAILED (stopped by the progress callback). */
int pmm_uncertainty_run(const pmm_campaign *c, const pmm_unc_spec *spec,
			const pmm_campaign_fit_opts *fo, const pmm_unc_opts *o,
			pmm_unc_result **out, pmm_error *err);
void pmm_unc_result_free(pmm_unc_result *r);

/* The combined covariance of condition cond (fit->cond index) laid into a
 * covariance draw source of the same condition (pmm_mc_source_covariance),
 * so that pmm_mc_run's manoeuvres carry the measurement uncertainty.
 * PMM_EINVAL when the source is of another condition or its coefficients
 * differ; PMM_ESINGULAR when the matrix is not positive semi-definite. */
/* The bar chart of the contributions (lib/plot_unc.c): per condition a
 * panel, per derivative a bar of the shares of u^2 that each input common to
 * all runs and the precision carry. *out is the caller's (pmm_plot_free;
 * write it with pmm_plot_write). */
struct pmm_plot;
int pmm_uncertainty_plot(const pmm_unc_result *r, struct pmm_plot **out, pmm_error *err);

int pmm_unc_to_mc_source(const pmm_unc_result *r, size_t cond, pmm_mc_source *s, pmm_error *err);

#endif
