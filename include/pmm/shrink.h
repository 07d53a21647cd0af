/* pmm/shrink.h: remedies for collinearity beyond stepwise selection. The
 * PMM polynomials are strongly collinear (v, v|v|, v^3; VIFs in the
 * hundreds), so least squares on all candidates spreads the information
 * over correlated terms (the paper's Table 2, model 1). Instead of dropping
 * terms, shrink:
 * - ridge regression, b = argmin |y - X b|^2 + lambda |D b|^2 with D the
 *   column norms (the penalty acts on unit-length columns), lambda chosen
 *   by generalised cross-validation, GCV = n RSS / (n - df)^2;
 * - truncated SVD: the least-squares solution on the k largest singular
 *   directions of the unit-column design, k chosen by GCV (or given).
 * Both come from one SVD of the unit-column design (GSL). Each fit carries
 * its effective degrees of freedom df = tr(H) (ridge: sum s^2/(s^2 +
 * lambda); TSVD: k), s^2 = RSS / (n - df), and the covariance of the
 * estimator s^2 V F S^-2 F V' (F the filter factors), so coefficients get
 * standard errors and t ratios like least squares (they are biased: a t
 * ratio of a shrunk coefficient measures its stability, not a test).
 * With lambda = 0, or k = p, both are ordinary least squares.
 *
 * Campaign level: for one fitted condition, every stage of every equation
 * refitted on all its candidate terms by OLS, ridge and TSVD (in the
 * sequential procedure the dynamic stage's responses follow the static
 * stage's new coefficients), the Table-2 report of each stage with the
 * selected model beside them, and a model per method for the simulator.
 * docs/uncertainty.md has the formulas and the Esso Osaka results. */
#ifndef PMM_SHRINK_H
#define PMM_SHRINK_H

#include <pmm/campaignfit.h>
#include <pmm/report.h>
#include <stdio.h>

enum pmm_shrink_method {
	PMM_SHRINK_OLS = 0,   /* least squares on all candidates (SVD) */
	PMM_SHRINK_RIDGE = 1,
	PMM_SHRINK_TSVD = 2,
	PMM_SHRINK_METHODS = 3
};

/* The penalty grid of the GCV search, relative to the largest squared
 * singular value of the unit-column design. */
#define PMM_SHRINK_LAMBDA_MIN 1e-12
#define PMM_SHRINK_LAMBDA_MAX 10.0

/* One fit. Arrays have p entries, in the design's column order and units.
 * Owned by the caller (pmm_shrink_fit_free). */
typedef struct pmm_shrink_fit {
	int method;
	size_t n, p;
	double lambda;     /* ridge penalty on unit-length columns; 0 otherwise */
	size_t k;          /* TSVD: directions kept; p (OLS) or 0 (ridge) */
	double df;         /* effective degrees of freedom tr(H) */
	double rss, s;     /* residual sum of squares, s = sqrt(rss / (n - df)) */
	double r;          /* multiple correlation, uncentred: sqrt(1 - rss / sum y^2) */
	double gcv;        /* n rss / (n - df)^2 */
	double cond;       /* s_max / s_min of the unit-column design */
	double *coef, *se, *t;
	double *sv;        /* singular values of the unit-column design, descending */
} pmm_shrink_fit;

void pmm_shrink_fit_free(pmm_shrink_fit *f);

/* Ridge fit of y (n) on X (n x p, row-major), n > p. lambda >= 0 is used
 * as given; lambda < 0 asks for the GCV choice (log grid over [LAMBDA_MIN,
 * LAMBDA_MAX] s_max^2, refined by golden section). Codes: PMM_OK,
 * PMM_EINVAL, PMM_EDATA (n <= p, non-finite or zero columns), PMM_ESINGULAR
 * (lambda = 0 on a rank-deficient design), PMM_ENOMEM, PMM_EFAILED. */
int pmm_shrink_ridge(const double *X, const double *y, size_t n, size_t p,
		     double lambda, pmm_shrink_fit **out);

/* Truncated-SVD fit keeping k directions (1..p), or k = 0 for the GCV
 * choice among those whose singular value exceeds 20 (n + p) eps s_max.
 * Same codes; PMM_ERANGE for k > p. */
int pmm_shrink_tsvd(const double *X, const double *y, size_t n, size_t p,
		    size_t k, pmm_shrink_fit **out);

/* ---- one fitted condition ---- */

typedef struct pmm_shrink_stage {
	int eq;
	char name[16];
	const pmm_design *design;           /* borrowed from the fit */
	const pmm_regress_result *selected; /* the chosen model's fit, borrowed */
	const unsigned char *chosen;        /* per column, borrowed */
	double *y[PMM_SHRINK_METHODS];      /* the responses each method used (n):
					     * the design's, or (sequential dynamic
					     * stage) corrected for that method's
					     * static coefficients */
	pmm_shrink_fit *fit[PMM_SHRINK_METHODS]; /* NULL: that fit failed (why[m]) */
	char why[PMM_SHRINK_METHODS][80];
} pmm_shrink_stage;

typedef struct pmm_shrink_condition {
	double h_T, Fn;
	size_t nstage;
	pmm_shrink_stage stage[6];
	pmm_model *model[PMM_SHRINK_METHODS]; /* condition 0: the fit's condition
					       * with every stage's coefficients
					       * from that method (NULL when a
					       * stage's fit failed) */
} pmm_shrink_condition;

/* Refits condition cond of fit (of campaign c; the fit's run analysis gives
 * the sequential procedure's static terms on the dynamic rows) by the
 * three methods, per stage on all its candidate terms, and builds the
 * models. *out is the caller's (pmm_shrink_condition_free). */
int pmm_shrink_condition_run(const pmm_campaign *c, const pmm_campaign_fit *fit,
			     size_t cond, pmm_shrink_condition **out, pmm_error *err);
void pmm_shrink_condition_free(pmm_shrink_condition *s);

/* Writes the Table-2 layout for one stage: one row per model (the selected
 * model, OLS on all candidates, ridge, TSVD), coefficients times o->scale
 * with t ratios below (|t| < tT marked *), and per model df, lambda or k,
 * STD, R and GCV. Text, Markdown or CSV (o->format; LaTeX is written as
 * Markdown). Returns PMM_OK or PMM_EIO.
 * CSV: one tidy table (docs/outputs.md), one row per model and term in it,
 * after o's keys: equation, stage, method (selected, OLS all terms, ridge
 * (GCV), tsvd (GCV)), term, estimate (plain, not scaled), t_value, df,
 * lambda, k, STD, R, GCV, note (why a method has no fit); no title line,
 * and no header row with o->no_header. */
int pmm_shrink_report(FILE *f, const pmm_shrink_stage *st, const pmm_report_opts *o);

#endif
