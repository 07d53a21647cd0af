/* regress_private.h: what the two least-squares engines (regress_dense.c,
 * regress_sparse.c) share with the common part (regress.c). An engine
 * checks its design, fills the numerical core of a result (coefficients,
 * aliased flags, unscaled covariance, residuals, leverages, rank, condition
 * number, aliasing) and hands it to pmm_regress_finish_, which derives every
 * statistic the same way for both, so that they cannot drift apart. */
#ifndef PMM_REGRESS_PRIVATE_H
#define PMM_REGRESS_PRIVATE_H

#include <pmm/regress.h>

#include <stddef.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* Input options with the defaults resolved. */
typedef struct pmm_regress_opts_ {
	double alpha;
	double rank_tol;
	double cond_warn;
	double vif_warn;
	unsigned flags;
	int rows;        /* fill the n-vectors (not NO_ROW_VECTORS) */
} pmm_regress_opts_;

/* An engine's design check (its matrix given, finite, a true intercept). */
typedef int (*pmm_regress_design_check_)(const pmm_regress_input *in, pmm_error *err);

/* An engine's entry: out must be given (*out is set to NULL); then checks
 * what does not depend on the engine (in, y, n, p, intercept index, alpha,
 * thresholds, n <= p, finite y), resolves the defaults into o, runs the
 * engine's design check (if any) and silences GSL's error handler. */
int pmm_regress_begin_(const pmm_regress_input *in, pmm_regress_result **out,
		       pmm_regress_opts_ *o, pmm_regress_design_check_ check, pmm_error *err);

/* An engine's exit: hands res out (PMM_OK, PMM_ESINGULAR with its message)
 * or frees it and says why (any other code, "in " engine). */
/* Out of memory in an engine: frees res (may be NULL) and says so for the
 * n x p fit of in ("a %zu x %zu " what). Returns PMM_ENOMEM. */
int pmm_regress_nomem_(pmm_regress_result *res, const pmm_regress_input *in, const char *what,
		       pmm_error *err);

int pmm_regress_done_(pmm_regress_result *res, int status, const char *engine,
		      pmm_regress_result **out, pmm_error *err);

/* A result with coef, names, cov_unscaled and (when rows) the n-vectors
 * allocated and zeroed; NULL when out of memory. */
pmm_regress_result *pmm_regress_result_alloc_(const pmm_regress_input *in,
					      const pmm_regress_opts_ *o,
					      pmm_regress_method method);

/* Allocates aliased[] and alias_comb[] for n_aliased columns. */
int pmm_regress_alloc_aliased_(pmm_regress_result *res, size_t n_aliased);

/* Derives the statistics. Needs from the engine: rank, rss, coef[].value,
 * coef[].aliased, cov_unscaled, cond, the n-vectors (or NULL), and colss[j]:
 * the column's sum of squares about its mean (has_intercept) or about zero
 * (no intercept), for VIF. y is the response. Returns PMM_OK or
 * PMM_ESINGULAR (rank < p). */
int pmm_regress_finish_(pmm_regress_result *res, const double *y,
			const double *colss);

/* Sum of squares about the mean (two-pass) and about zero. */
double pmm_regress_css_(const double *v, size_t n, size_t stride);
double pmm_regress_uss_(const double *v, size_t n, size_t stride);

/* The refinement rule of both engines. Without refinement the relative
 * error of the coefficients of a backward stable QR solution is bounded by
 * about eta = eps (cond + cond^2 ||r|| / ||X b||) (Higham, Accuracy and
 * Stability of Numerical Algorithms, 2nd ed., 20.1; cond of the
 * column-scaled X). A fit whose eta exceeds PMM_REGRESS_REFINE_ETA_ is
 * refined (NIST: Filip 22, Longley 1.5e-9, Wampler1-5 5e-13 to 2e-8);
 * below it (Norris 6e-16, Pontius 4e-15, a 10 000 x 20 cubic design
 * 1.5e-14) the bound promises 13 digits and the first solution is kept.
 * An exact fit (||r|| <= 100 eps ||X b||) is refined too, so that its RSS
 * is exactly 0. The bound is normwise in the scaled coordinates, hence the
 * margin: a small coefficient of a large column can lose a few more digits
 * than it says (Wampler1 unrefined: 9.8). fit2 = ||X b||^2 and res2 =
 * ||r||^2 as the factorisation gives them; NO_REFINE and ALWAYS_REFINE in
 * flags decide first. */
#define PMM_REGRESS_REFINE_ETA_ 1e-13
int pmm_regress_wants_refine_(unsigned flags, double cond, double fit2, double res2);

/* Default relative rank tolerance for an n x p problem. */
double pmm_regress_default_tol_(size_t n, size_t p);

/* ---- tall-skinny QR over row blocks (regress_tsqr.c) ----
 * Rows are appended one at a time (pmm_tsqr_row_ returns room for p1
 * values, zeroed or not: the caller writes all of them); finish returns R
 * (p1 x p1 row-major, upper triangle, owned by the object). */
typedef struct pmm_tsqr_ pmm_tsqr_;
#define PMM_TSQR_BLOCK_ 128 /* rows folded at a time */
/* Designs of at most this many columns are factored by row blocks into a
 * dense R also when they come as CSC (regress_sparse.c); wider ones by
 * SuiteSparseQR. */
#define PMM_TSQR_MAX_P_ 128
pmm_tsqr_ *pmm_tsqr_alloc_(size_t p1);
void pmm_tsqr_free_(pmm_tsqr_ *t);
double *pmm_tsqr_row_(pmm_tsqr_ *t);
/* Room for k <= PMM_TSQR_BLOCK_ consecutive rows, zeroed. */
double *pmm_tsqr_rows_(pmm_tsqr_ *t, size_t k);
const double *pmm_tsqr_finish_(pmm_tsqr_ *t);
/* Appends the rows of [X D^-1, y] (X row-major n x (p1 - 1)). */
void pmm_tsqr_dense_(pmm_tsqr_ *t, const double *X, const double *y, size_t n,
		     const double *inv_scale);

/* ---- the workspace's insides, for the update below (regress_ws.c) ----
 * The (p+1) x (p+1) row-major R of the column-scaled [X y] and the p + 1
 * column norms behind it (1 for a zero column). */
const double *pmm_regress_ws_triangle_(const pmm_regress_ws *ws);
const double *pmm_regress_ws_scale_(const pmm_regress_ws *ws);

/* ---- the QR of a column subset, updated a column at a time
 * (regress_update.c) ----
 * Starts as the empty model on r ((p+1) x (p+1) row-major: R of the QR of
 * [X D^-1, y / yscale], the workspace's or the row blocks'; borrowed, it must
 * outlive the object). add and drop change the model by one column
 * (PMM_EINVAL: out of range, already in, not in); move_to reaches model
 * in[0..p-1] by the fewest updates, or from the empty model when that is
 * shorter (and every 4 (p+1) updates, to bound the rounding). cols gives
 * the k columns in increasing order. triangle writes the (k+1) x (k+1)
 * row-major triangle of [X_S D^-1, y], D the workspace's column norms, in
 * the layout of pmm_tsqr_finish_: R_S, Q'y in the last column and the
 * residual norm in the corner. rss is the residual sum of squares. */
typedef struct pmm_qrup_ pmm_qrup_;
int pmm_qrup_alloc_(const double *r, size_t p, double yscale, pmm_qrup_ **out);
void pmm_qrup_free_(pmm_qrup_ *u);
void pmm_qrup_reset_(pmm_qrup_ *u);
int pmm_qrup_add_(pmm_qrup_ *u, size_t j);
int pmm_qrup_drop_(pmm_qrup_ *u, size_t j);
int pmm_qrup_move_to_(pmm_qrup_ *u, const unsigned char *in);
size_t pmm_qrup_k_(const pmm_qrup_ *u);
const size_t *pmm_qrup_cols_(const pmm_qrup_ *u);
double pmm_qrup_rss_(const pmm_qrup_ *u);
void pmm_qrup_triangle_(const pmm_qrup_ *u, double *r);
/* The p flags of the current model. */
const unsigned char *pmm_qrup_in_(const pmm_qrup_ *u);
/* The RSS of the current model with column j (not in) added, O(p - k),
 * NaN when the column's part orthogonal to the model has norm <= tol (of
 * the unit-scaled column: collinear); with column j (in) dropped,
 * O((k - position of j)^2), work holding (p+1)^2 values. Neither changes
 * the factorisation: they score the moves of a stepwise search. */
double pmm_qrup_rss_added_(const pmm_qrup_ *u, size_t j, double tol);
double pmm_qrup_rss_dropped_(const pmm_qrup_ *u, size_t j, double *work);

/* The dense engine's fit of the in->p columns map[0..in->p-1] of the
 * n x ld row-major design X, from a triangle r of [X_S D^-1, y] obtained
 * by other means (an updated factorisation; layout of pmm_tsqr_finish_),
 * scale[] the norms D and colss[] the columns' sums of squares for VIF
 * (about the mean with an intercept, about zero without), both indexed by
 * the design's columns. in->X is ignored; in->names, y, alpha, the
 * intercept and the flags are as for pmm_regress_dense, and the result is
 * that of pmm_regress_dense on the gathered columns to rounding: the same
 * rank decision, condition number, statistics and, from one pass over the
 * rows, residuals and leverages. X must be finite (not checked). When the
 * refinement rule asks for the full path, *out is NULL and PMM_OK is
 * returned: the caller then fits from scratch. */
int pmm_regress_dense_from_r_(const pmm_regress_input *in, const double *X, size_t ld,
			      const size_t *map, const double *r, const double *scale,
			      const double *colss, pmm_regress_result **out,
			      pmm_error *err);

#pragma GCC visibility pop

#endif
