/* Private to lib/uncertainty*.c: the engine that lays input errors on the
 * runs and refits, and the precision's closed form. */
#ifndef PMM_UNCERTAINTY_PRIVATE_H
#define PMM_UNCERTAINTY_PRIVATE_H

#include <pmm/uncertainty.h>

#include <stddef.h>

#pragma GCC visibility push(hidden)

/* An estimable coefficient of a condition: its equation, stage, column of
 * the stage's design and its value in the stage's fit. */
typedef struct unc_coef {
	int eq;
	const pmm_fit_stage *stage;
	size_t j;
	const pmm_regress_coef *rc;
} unc_coef;

/* A condition's coefficients: the chosen ones (pmm_campaign_fit_ncoef's
 * order), of which keep[0..nkeep) are estimable (pmm_mc_source_coef's),
 * kept[a] the coefficient keep[a]. */
typedef struct unc_cond {
	size_t nkeep;
	size_t *keep;
	unc_coef *kept;
} unc_cond;

typedef struct unc_eng {
	const pmm_campaign *c;
	const pmm_unc_spec *sp;
	const pmm_campaign_fit_opts *fo;
	const pmm_campaign_fit *fit;
	size_t nrun;
	pmm_run_log **log;      /* per run; NULL for a run the fit does not use */
	unsigned char *used;    /* the run is in the fit's rows */
	size_t *cond_of;        /* its condition */
	size_t ncond;
	size_t *first, *nc;     /* per condition: offset into the all-coefficient vector, count */
	size_t nall;
	unc_cond *cinfo;
	double drho_dt;         /* kg/m^3/K at the water temperature */
} unc_eng;

typedef struct unc_ws {
	pmm_run_result *res;    /* the nominal results, changed and restored by an evaluation */
	double *b, *b2;         /* nall */
	pmm_campaign *cc;       /* the campaign with its ship perturbed */
	pmm_fit_rows **rows;    /* per condition: its rows, kept between evaluations */
	size_t nrows;
} unc_ws;

int unc_ws_new(const unc_eng *E, unc_ws **out);
void unc_ws_free(unc_ws *w);
/* The threaded loops' workspace callbacks (pmm_parallel_job's
 * ws_new, ws_free): user is a context whose first member is the engine
 * (const unc_eng *E, as lin_ctx and mc_ctx). */
int unc_job_ws_new(void *user, void **ws);
void unc_job_ws_free(void *ws);
int unc_eval(const unc_eng *E, unc_ws *w, const double *e, const double *erun, long only_run,
	     double *b, pmm_error *err);
/* Puts the nominal results and rows back for the runs an evaluation of
 * only_run (-1: all) changed. */
void unc_restore(const unc_eng *E, unc_ws *w, long only_run);
void unc_components(const pmm_run_result *r, double out[PMM_UNC_NCOMP]);

/* The Monte Carlo draws (lib/uncertainty_mc.c). */
typedef struct mc_ctx {
	const unc_eng *E;
	const pmm_unc_opts *o;
	pmm_mc_source **prec;  /* per condition: the precision as a draw source (may be NULL) */
	double *values;        /* ndraws x nall */
	int *status;
} mc_ctx;
_Static_assert(offsetof(mc_ctx, E) == 0, "unc_job_ws_new reads the engine first");

/* Runs o->ndraws draws into M->values; counts the failed ones in R
 * (n_failed, first_failure) and sets R->ndraws. */
int unc_monte_carlo(const unc_eng *E, const pmm_unc_opts *o, mc_ctx *M, pmm_unc_result *R,
		    pmm_error *err);

/* The precision (type A) covariance of every condition, P[k] (nc[k]^2, the
 * chosen coefficients' order), and of every used run's components, prun
 * (nrun x PMM_UNC_NCOMP standard deviations): from the repeats where the
 * spec allows and the campaign has them, else from the regression
 * (lib/uncertainty_prec.c). */
int unc_precision(const unc_eng *E, double **P, double *prun, int *method, size_t *ngroups,
		  pmm_error *err);

#pragma GCC visibility pop

#endif
