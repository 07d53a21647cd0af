/* pmm/regress.h: ordinary least squares with the full statistics of a
 * significance report (the Esso Osaka paper's Table 2): coefficients, SEs,
 * t and p, confidence intervals, VIF, R^2 (centred or uncentred), F, AIC,
 * BIC, PRESS and the condition number, with rank deficiency reported by
 * naming the aliased columns and the combination they depend on.
 *
 * Two engines fill the same result: a dense one (row-major design) and a
 * sparse one (compressed-column design) for large stacked multi-mode
 * campaigns. Both take the triangle of a Householder QR over blocks of rows
 * (SuiteSparseQR's for CSC designs wider than 128 columns) and decide the
 * rank by GSL's column-pivoted QR of it; both refine where the conditioning
 * asks for it. A third
 * entry point, the RSS workspace, serves term selection, which needs only the
 * residual sum of squares of many column subsets.
 *
 * Formulas and conventions: docs/statistics.md. */
#ifndef PMM_REGRESS_H
#define PMM_REGRESS_H

#include <stddef.h>

#include <pmm/error.h>

/* ---- defaults (used when the corresponding input field is 0) ---- */

/* Significance level of confidence intervals and critical values. */
#define PMM_REGRESS_ALPHA_DEFAULT 0.05
/* Condition number (Belsley-Kuh-Welsch: of X with unit-length columns)
 * above which the result carries PMM_REGRESS_WARN_COND. */
#define PMM_REGRESS_COND_WARN_DEFAULT 30.0
/* VIF above which the result carries PMM_REGRESS_WARN_VIF. */
#define PMM_REGRESS_VIF_WARN_DEFAULT 10.0
/* The rank tolerance is relative to the largest |R_ii| of the QR of the
 * column-scaled design: a pivot |R_kk| <= tol * |R_00| ends the rank. The
 * default (rank_tol = 0) is 20 (n + p) DBL_EPSILON, SuiteSparseQR's rule for
 * unit-length columns, so both engines decide alike. */
#define PMM_REGRESS_RANK_TOL_RULE "20*(n+p)*DBL_EPSILON"

/* Input flags. */
enum {
	/* Accept n == p (df_resid = 0). By default n <= p is refused with
	 * PMM_EDATA. See pmm_regress_result.saturated for what is defined. */
	PMM_REGRESS_ALLOW_SATURATED = 1u << 0,
	/* Do not fill the n-vectors fitted, resid and leverage (and skip the
	 * leverage computation, hence PRESS is NaN). For large n. */
	PMM_REGRESS_NO_ROW_VECTORS = 1u << 1,
	/* Skip the iterative refinement of the coefficients (extended
	 * precision residuals, Bjorck's augmented system): faster, but only
	 * backward stable, losing about log10(cond^2 * |r| / |X b|) digits on
	 * badly conditioned, poorly fitting designs (NIST Wampler4/5). */
	PMM_REGRESS_NO_REFINE = 1u << 2,
	/* Added after the first version of this header. By default the dense
	 * engine refines only where the conditioning asks for it: when
	 * eps (cond + cond^2 |r| / |X b|) > 1e-13 (docs/statistics.md,
	 * "Refinement"); this flag refines every fit (NO_REFINE wins). */
	PMM_REGRESS_ALWAYS_REFINE = 1u << 3
};

/* Warning bits of pmm_regress_result.warnings: the fit succeeded, but the
 * reader of the report should know. */
enum {
	PMM_REGRESS_WARN_COND = 1u << 0,      /* cond > cond_warn */
	PMM_REGRESS_WARN_VIF = 1u << 1,       /* some VIF > vif_warn */
	PMM_REGRESS_WARN_ALIASED = 1u << 2,   /* rank < p: aliased columns */
	PMM_REGRESS_WARN_SATURATED = 1u << 3, /* df_resid == 0 */
	PMM_REGRESS_WARN_LEVERAGE = 1u << 4,  /* some h_ii == 1: PRESS infinite */
	PMM_REGRESS_WARN_UNCENTRED_VIF = 1u << 5 /* no intercept: VIF uncentred */
};

/* Which total sum of squares R^2, adj R^2 and F use (R's summary.lm). */
typedef enum pmm_regress_convention {
	PMM_REGRESS_UNCENTRED = 0, /* no intercept: total SS = sum y^2 */
	PMM_REGRESS_CENTRED = 1    /* intercept: total SS = sum (y - ybar)^2 */
} pmm_regress_convention;

/* Which engine produced a result. */
typedef enum pmm_regress_method {
	PMM_REGRESS_DENSE = 0,
	PMM_REGRESS_SPARSE = 1
} pmm_regress_method;

/* A sparse design in compressed-column form (CSC), 0-based: the nonzeros of
 * column j are values[colptr[j] .. colptr[j+1]-1] at rows rowind[...],
 * with row indices strictly increasing within a column (sorted, no
 * duplicates). colptr has ncol + 1 entries and colptr[0] == 0. When the
 * caller builds one, the caller owns the arrays; pmm_regress_csc_from_dense
 * allocates one that pmm_regress_csc_free releases. */
typedef struct pmm_regress_csc {
	size_t nrow, ncol;
	long *colptr;
	long *rowind;
	double *values;
} pmm_regress_csc;

/* The input bundle, all borrowed (read only, not kept after the call).
 * Zero-initialise it and set what applies:
 *   n, p       rows and columns of the design
 *   X          dense design, row-major: X[i * p + j] (pmm_regress_dense)
 *   A          sparse design with A->nrow == n, A->ncol == p
 *              (pmm_regress_sparse); X is then ignored
 *   y          response, n values
 *   names      p column names, or NULL for "x1" .. "xp"
 *   has_intercept  1 when column intercept_col is the model's constant
 *              term (it must be constant and nonzero): R^2, F and VIF are
 *              then centred; 0 for a model without a constant (uncentred).
 *              Zero-initialised means "no intercept": say so explicitly.
 *   alpha      significance level in (0, 1); 0 means the default
 *   rank_tol   relative rank tolerance (see above); 0 means the default
 *   cond_warn, vif_warn  warning thresholds; 0 means the defaults
 *   flags      PMM_REGRESS_ALLOW_SATURATED | PMM_REGRESS_NO_ROW_VECTORS */
typedef struct pmm_regress_input {
	size_t n, p;
	const double *X;
	const pmm_regress_csc *A;
	const double *y;
	const char *const *names;
	int has_intercept;
	size_t intercept_col;
	double alpha;
	double rank_tol;
	double cond_warn;
	double vif_warn;
	unsigned flags;
} pmm_regress_input;

/* One coefficient of the fit. An aliased (not estimable) coefficient has
 * value 0 and se, t, p_value, ci_low, ci_high and vif NaN. vif is NaN for
 * the intercept itself. */
typedef struct pmm_regress_coef {
	const char *name; /* owned by the result */
	double value;
	double se;
	double t;
	double p_value;   /* two-sided, 2 Q_t(|t|, df_resid) */
	double ci_low, ci_high; /* value -/+ t_crit * se */
	double vif;
	int aliased;
} pmm_regress_coef;

/* Everything a fit produces. Allocated by the fitting functions, owned by
 * the caller, released with pmm_regress_result_free. Arrays are in the
 * input's column order; matrices row-major. */
typedef struct pmm_regress_result {
	pmm_regress_method method;
	int status;               /* PMM_OK, or PMM_ESINGULAR when rank < p */
	size_t n;                 /* observations */
	size_t ncol;              /* columns given (p of the input) */
	size_t rank;              /* numerical rank; p in the formulas */
	size_t df_model;          /* rank - 1 with an intercept, else rank */
	size_t df_resid;          /* n - rank */
	int has_intercept;        /* as in the input */
	size_t intercept_col;
	pmm_regress_convention convention;
	int saturated;            /* df_resid == 0: s, SE, t, p, CI, F, adj R^2,
				     t_crit, F_crit are NaN by definition */
	double alpha;             /* as used */
	double rank_tol;          /* relative tolerance as used */

	double rss;               /* residual sum of squares */
	double tss;               /* total SS of the convention */
	double mss;               /* tss - rss */
	double s;                 /* residual SD, sqrt(rss / df_resid) */
	double r2, adj_r2, r;     /* R^2, adjusted R^2, R = sqrt(R^2) */
	double f;                 /* F = (mss / df_model) / s^2 */
	double f_df1, f_df2;      /* df_model, df_resid */
	double f_p;               /* Q_F(f; df1, df2) */
	double f_crit;            /* FT: Q_F^-1(alpha; df1, df2) */
	double t_crit;            /* tT: Q_t^-1(alpha / 2; df_resid) */
	double aic;               /* n ln(rss/n) + 2 rank (R's extractAIC) */
	double bic;               /* n ln(rss/n) + rank ln n */
	double press;             /* sum (e_i / (1 - h_ii))^2 */
	double cond;              /* condition number of X with unit columns */

	unsigned warnings;        /* PMM_REGRESS_WARN_* bits */
	double cond_warn, vif_warn; /* thresholds as used */

	pmm_regress_coef *coef;   /* ncol entries */
	double *cov_unscaled;     /* ncol x ncol: (X'X)^-1 of the estimable
				     columns, zero rows/cols for aliased ones;
				     the covariance is s^2 times this */
	double *fitted;           /* n, or NULL with NO_ROW_VECTORS */
	double *resid;            /* n, y - fitted, or NULL */
	double *leverage;         /* n, h_ii, or NULL */

	size_t n_aliased;         /* ncol - rank */
	size_t *aliased;          /* n_aliased column indices */
	double *alias_comb;       /* n_aliased x ncol: row a expresses column
				     aliased[a] as a combination of the
				     estimable columns (0 elsewhere) */
	char *names_storage_;     /* private: storage behind coef[].name */
	/* Added after the first version of this header: */
	int refined;              /* 1 when the coefficients were iteratively
				     refined, by the rule of
				     PMM_REGRESS_ALWAYS_REFINE (both engines) */
} pmm_regress_result;

/* Fits y on the dense design in->X by QR with column pivoting (GSL) after
 * scaling the columns to unit 2-norm. The triangle comes from a Householder
 * QR over blocks of rows (tall-skinny QR); its p x p pivoted QR decides the
 * rank. A fit that the refinement rule flags (or any with
 * PMM_REGRESS_ALWAYS_REFINE) is redone by GSL's pivoted QR of the whole
 * design and refined (docs/statistics.md).
 *
 * On PMM_OK and on PMM_ESINGULAR *out is a new result (the caller frees it);
 * with PMM_ESINGULAR it describes the rank-deficient problem: rank, aliased
 * columns, their combinations, condition number, and the fit of the
 * estimable columns. On any other code *out is NULL and err (if not NULL)
 * says why: PMM_EINVAL (NULL pointers, intercept index out of range, bad
 * alpha or thresholds), PMM_EDATA (n <= p, non-finite values, an intercept
 * column that is not constant), PMM_ENOMEM, PMM_EFAILED (a GSL routine
 * failed). */
int pmm_regress_dense(const pmm_regress_input *in, pmm_regress_result **out,
		      pmm_error *err);

/* The same fit on the sparse design in->A, never densified: R and Q'y by
 * the row-block Householder QR (up to 128 columns) or SuiteSparseQR's
 * factorisation of blocks of rows (wider), then solve; (X'X)^-1 from
 * W = E R^-1. Same codes and result as
 * pmm_regress_dense; additionally PMM_EDATA for a malformed CSC (unsorted or
 * out-of-range row indices). When rank < p the condition number is reported
 * as +inf (R is not available to this engine). */
int pmm_regress_sparse(const pmm_regress_input *in, pmm_regress_result **out,
		       pmm_error *err);

/* Releases a result; NULL is a no-op. */
void pmm_regress_result_free(pmm_regress_result *res);

/* Writes the aliased columns as text, one per line, e.g.
 * "x3 = 2*x2 - 1*x1" (coefficients %.6g; terms with relative weight below
 * 1e-9 omitted). Writes "" when there are none. Returns the length the full
 * text needs (like snprintf), so a caller may size a buffer; buf may be NULL
 * when size is 0. */
size_t pmm_regress_aliased_text(const pmm_regress_result *res, char *buf,
				size_t size);

/* Builds a CSC copy of a dense row-major n x p matrix, dropping exact zeros.
 * *out is owned by the caller (pmm_regress_csc_free). Codes: PMM_EINVAL,
 * PMM_ENOMEM. */
int pmm_regress_csc_from_dense(const double *X, size_t n, size_t p,
			       pmm_regress_csc **out);

/* Releases a CSC built by pmm_regress_csc_from_dense; NULL is a no-op. */
void pmm_regress_csc_free(pmm_regress_csc *A);

/* ---- RSS of column subsets, for term selection ----
 *
 * The workspace holds the triangular factor R of the QR of the
 * column-scaled [X y] ((p+1) x (p+1)), computed once. Because
 * ||y - X_S b|| = ||r_y - R_S b|| for every subset S, a subset's RSS then
 * costs a small problem independent of n:
 *   PMM_RSS_FAST      Cholesky of the subset's Gram matrix R_S'R_S bordered
 *                     by r_y (k^3/6 flops). Relative error of the RSS grows
 *                     like eps * cond(X_S)^2 * ||y||^2 / RSS: fine for ranking
 *                     thousands of subsets, not for certified digits.
 *   PMM_RSS_ACCURATE  Householder QR of [R_S r_y] ((p+1) x k), error like
 *                     eps * cond(X_S), as good as a full refit.
 * A subset whose columns are collinear (pivot below the tolerance: 1e-12
 * on the squared pivot for FAST, the rank rule above for ACCURATE) yields
 * PMM_ESINGULAR; the RSS is then left unset. */
typedef struct pmm_regress_ws pmm_regress_ws;

typedef enum pmm_regress_rss_method {
	PMM_RSS_FAST = 0,
	PMM_RSS_ACCURATE = 1
} pmm_regress_rss_method;

/* X row-major n x p, y n values, borrowed. Codes: PMM_EINVAL, PMM_EDATA
 * (non-finite values, n == 0), PMM_ENOMEM, PMM_EFAILED. */
int pmm_regress_ws_new(const double *X, const double *y, size_t n, size_t p,
			 pmm_regress_ws **out);

/* Releases a workspace; NULL is a no-op. */
void pmm_regress_ws_free(pmm_regress_ws *ws);

/* RSS of the regression of y on the k columns cols[0..k-1] (distinct
 * indices < p, any order; k == 0 gives sum y^2). Codes: PMM_EINVAL
 * (bad index, repeated index, k > p), PMM_ESINGULAR. No allocation. */
int pmm_regress_ws_rss(pmm_regress_ws *ws, const size_t *cols, size_t k,
		       pmm_regress_rss_method method, double *rss);

/* n, p, sum y^2 and sum (y - ybar)^2 of the workspace's data. */
size_t pmm_regress_ws_n(const pmm_regress_ws *ws);
size_t pmm_regress_ws_p(const pmm_regress_ws *ws);
double pmm_regress_ws_tss(const pmm_regress_ws *ws, pmm_regress_convention c);

#endif
