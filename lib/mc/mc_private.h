/* Private to lib/mc*.c: the draw source's insides (coefficient blocks with their Cholesky factors, the
 * bootstrap's per-run rows), the threaded engine with per-thread
 * workspaces, and the blocks of a sequential fit with their held static
 * terms. */
#ifndef PMM_MC_PRIVATE_H
#define PMM_MC_PRIVATE_H

#include <pmm/mc.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* One stage of one equation: the chosen estimable terms. */
typedef struct mc_block {
	int eq;
	size_t k;             /* coefficients */
	size_t first;         /* index of the first in the source's vector */
	pmm_term *term;
	double *value;        /* nominal */
	double *se;
	double *chol;         /* k x k lower factor of the covariance (covariance source) */
	/* bootstrap: the stage's rows on the chosen columns */
	size_t n;             /* rows */
	double *X;            /* n x k */
	double *y;            /* n */
	int *run;             /* n: run index of each row (rows of a run are contiguous) */
	int held;             /* index of the block whose terms are held (sequential dynamic), -1 */
	double *H;            /* n x k_held: the held terms on these rows */
	double *G;            /* covariance source, k x k_held: the gain (X'X)^-1 X'H by which
			       * the held coefficients' error moves these, b -= G (b_held* - b_held) */
	int has_intercept;    /* the constant column is an intercept */
	size_t intercept_col;
} mc_block;

/* Runs used by a condition, grouped by mode, for resampling. */
typedef struct mc_mode_group {
	int mode;
	size_t nrun;
	int *run;
} mc_mode_group;

struct pmm_mc_source {
	int method;
	size_t ncoef;
	size_t nblock;
	mc_block *block;
	size_t ngroup;
	mc_mode_group *group;
	size_t maxrun;        /* largest run index + 1 */
	double scale;         /* covariance factor */
	char note[400];       /* what the draws leave out */
	pmm_model *model;     /* a copy of the fitted condition */
	size_t cond;
	double *full;         /* ncoef x ncoef square root of a covariance laid in
			       * (pmm_mc_source_set_covariance); NULL: the blocks' own */
};

/* The blocks of condition cond of fit (terms, nominal values, SEs), in
 * the order X, Y, N and stage by stage, with a copy of the condition; no
 * draw data yet. */
int mc_source_blocks(const pmm_campaign_fit *fit, size_t cond, int method,
		     pmm_mc_source **out);

/* One bootstrap draw from stream r (lib/mc_boot.c). */
int mc_bootstrap_draw(const pmm_mc_source *s, pmm_mc_rng *r, double *coef);

/* The bootstrap refit for given run multiplicities count[0..maxrun):
 * all ones reproduces the fit. */
int mc_bootstrap_refit(const pmm_mc_source *s, const int *count, double *coef);

/* Writes the source's coefficients coef[0..ncoef) into condition cond of m. */
int mc_model_set(pmm_model *m, size_t cond, const pmm_mc_source *s,
		 const double *coef);

/* ---- the threaded engine ---- */

typedef struct mc_engine {
	void *user;
	size_t nout;
	/* per-thread workspace: made once per thread (may be NULL) */
	int (*ws_new)(void *user, void **ws);
	void (*ws_free)(void *ws);
	/* one draw: coef -> out[0..nout) */
	int (*eval)(void *user, void *ws, const double *coef, double *out);
} mc_engine;

/* Runs every draw: values (ndraws x nout) and status (ndraws) are filled
 * in draw order whatever the threads did. */
int mc_engine_run(const pmm_mc_source *src, const pmm_mc_opts *o,
		  const mc_engine *e, double *values, int *status);

/* ---- sequential fits: the static terms on the dynamic rows ---- */

/* B's rows on its chosen columns: B->n, X, y, run (from the stage's design). */
int mc_block_rows(const pmm_fit_stage *st, mc_block *B);

/* For every sequential dynamic block of s (rows already attached): held =
 * the equation's static block and H = its terms on the dynamic rows. */
int mc_attach_held(const pmm_fit_condition *fc, pmm_mc_source *s, const pmm_run_result *res);

/* Least squares of y on X (n x k) by GSL's truncated SVD, with the
 * regression's rank rule: PMM_ESINGULAR when X is rank deficient. */
int mc_ols(const double *X, const double *y, size_t n, size_t k, double *b);

/* B->G = (X'X)^-1 X' H for dynamic block B holding static block S. */
int mc_held_gain(mc_block *B, const mc_block *S);

#pragma GCC visibility pop

#endif
