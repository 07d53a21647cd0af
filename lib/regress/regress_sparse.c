/* The sparse least-squares engine, for stacked multi-mode designs where
 * each row touches only the terms of its mode. Its memory does not grow
 * with n beyond the caller's design and one double-double residual:
 *   - a Q-less QR: SuiteSparseQR factors the (exactly power-of-two scaled)
 *     design block of rows by block of rows, each block stacked under the
 *     R of the rows before it, returning R and Q'y only, so that neither
 *     Householder vectors nor a whole-matrix front are ever held;
 *   - the rank decision on that p x p R by GSL's column-pivoted QR, as the
 *     dense engine makes it, which gives E and R11;
 *   - coefficients from R11 and Q'y, refined by corrected semi-normal
 *     equations with residuals and A'r from A in double-double;
 *   - (X'X)^-1 from W = E R^-1 (p x p), leverages h_ii = ||W' a_i||^2 and
 *     residuals row block by row block from A and W.
 * The statistics are those of regress.c, shared with the dense engine
 * (docs/statistics.md, sections 1 and 8). */
#include "regress_private.h"

#include <SuiteSparseQR_C.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Rows per block in the leverage pass. */
#define LEVERAGE_BLOCK 2048
/* The most doubles one block's frontal matrix may take in the blocked
 * factorization (16 MiB): the memory of the engine, whatever n. */
#define FRONT_BUDGET ((size_t)1 << 21)
/* Refinement steps at most (as the dense engine). */
#define PMM_REGRESS_REFINE_MAX 10

int pmm_regress_csc_from_dense(const double *X, size_t n, size_t p,
			       pmm_regress_csc **out)
{
	if (!out)
		return PMM_EINVAL;
	*out = NULL;
	if (!X || n == 0 || p == 0)
		return PMM_EINVAL;
	size_t nnz = 0;
	for (size_t k = 0; k < n * p; k++)
		nnz += X[k] != 0.0;
	pmm_regress_csc *A = calloc(1, sizeof *A);
	if (!A)
		return PMM_ENOMEM;
	A->nrow = n;
	A->ncol = p;
	A->colptr = malloc((p + 1) * sizeof *A->colptr);
	A->rowind = malloc((nnz ? nnz : 1) * sizeof *A->rowind);
	A->values = malloc((nnz ? nnz : 1) * sizeof *A->values);
	if (!A->colptr || !A->rowind || !A->values) {
		pmm_regress_csc_free(A);
		return PMM_ENOMEM;
	}
	long at = 0;
	for (size_t j = 0; j < p; j++) {
		A->colptr[j] = at;
		for (size_t i = 0; i < n; i++) {
			double v = X[i * p + j];
			if (v != 0.0) {
				A->rowind[at] = (long)i;
				A->values[at++] = v;
			}
		}
	}
	A->colptr[p] = at;
	*out = A;
	return PMM_OK;
}

void pmm_regress_csc_free(pmm_regress_csc *A)
{
	if (!A)
		return;
	free(A->colptr);
	free(A->rowind);
	free(A->values);
	free(A);
}

/* A CSC as the header promises it: monotone column pointers, sorted
 * in-range rows, finite values; and an intercept column full and constant. */
static int check_csc(const pmm_regress_input *in, pmm_error *err)
{
	if (!in->A)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL sparse design A");
	const pmm_regress_csc *A = in->A;
	if (A->nrow != in->n || A->ncol != in->p)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: sparse design is %zu x %zu, input says %zu x %zu",
				     A->nrow, A->ncol, in->n, in->p);
	if (!A->colptr || A->colptr[0] != 0)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "regress: CSC colptr[0] must be 0");
	for (size_t j = 0; j < A->ncol; j++) {
		long b = A->colptr[j], e = A->colptr[j + 1];
		if (e < b)
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "regress: CSC colptr decreases at column %zu", j);
		for (long k = b; k < e; k++) {
			long r = A->rowind[k];
			if (r < 0 || (size_t)r >= A->nrow || (k > b && r <= A->rowind[k - 1]))
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "regress: CSC column %zu: row index %ld out of range or unsorted",
						     j, r);
			if (!isfinite(A->values[k]))
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "regress: CSC value at row %ld, column %zu is not finite",
						     r, j);
		}
	}
	if (in->has_intercept) {
		size_t c = in->intercept_col;
		long b = A->colptr[c], e = A->colptr[c + 1];
		int ok = (size_t)(e - b) == A->nrow;
		for (long k = b; ok && k < e; k++)
			ok = A->values[k] == A->values[b];
		if (!ok)
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "regress: intercept column %zu is not a nonzero constant", c);
	}
	return PMM_OK;
}

/* What the sparse fit holds, freed in one place. The design itself is
 * read from the caller's CSC throughout; A~ = A D^-1 (D = diag(scale)) is
 * applied on the fly, exactly, since the scales are powers of two. */
typedef struct sparse_ws {
	cholmod_common cc;
	int started;
	const pmm_regress_csc *A;  /* the caller's design */
	double *scale;             /* p powers of two near the column norms */
	double *norm;              /* p column norms (1 for a zero column) */
	double *colss;             /* p column SS for VIF */
	long *cur;                 /* p per-column cursors of a row pass */
	double *rf;                /* p x p, row-major: R of A~, natural order */
	double *cf;                /* p: the matching Q'y */
	size_t *perm;              /* p: column of A~ at pivot position k (E) */
	double *r11;               /* rank x rank, row-major: the triangle R11 */
	double *w;                 /* p x p, row-major: E R^-1 (scaled) */
	double *bs;                /* p scaled coefficients */
	double *c;                 /* rank: (Q'y)_1, then scratch */
	double rho;                /* ||r|| from the row-block factorisation,
				      NaN from SuiteSparseQR's */
	size_t n, p, rank;
} sparse_ws;

static void sparse_ws_free(sparse_ws *s)
{
	if (s->started)
		cholmod_l_finish(&s->cc);
	free(s->scale);
	free(s->norm);
	free(s->colss);
	free(s->cur);
	free(s->rf);
	free(s->cf);
	free(s->perm);
	free(s->r11);
	free(s->w);
	free(s->bs);
	free(s->c);
}

/* The failure of a cholmod/SPQR call, as a status. */
static int cc_status(const cholmod_common *cc)
{
	return cc->status == CHOLMOD_OUT_OF_MEMORY ? PMM_ENOMEM : PMM_EFAILED;
}

/* The power of two nearest a column norm (1 for a zero column). Scaling by
 * it is exact, so A~ D = A holds to the last bit: the refinement, which
 * works on A~, refines the user's problem rather than a rounded copy, and
 * Householder QR of A~ is that of A with exactly scaled columns. */
static double pow2_scale(double norm)
{
	if (!(norm > 0.0))
		return 1.0;
	int e;
	double m = frexp(norm, &e); /* norm = m 2^e, m in [0.5, 1) */
	return ldexp(1.0, m >= 0.70710678118654752 ? e : e - 1);
}

/* Column scales (A~ has lengths in [1/sqrt 2, sqrt 2)), norms, and the
 * column sums of squares for VIF. */
static void column_stats(sparse_ws *s, const pmm_regress_input *in)
{
	const pmm_regress_csc *A = in->A;
	for (size_t j = 0; j < s->p; j++) {
		long b = A->colptr[j], e = A->colptr[j + 1];
		double ss = 0.0, sum = 0.0;
		for (long k = b; k < e; k++) {
			ss += A->values[k] * A->values[k];
			sum += A->values[k];
		}
		s->scale[j] = pow2_scale(sqrt(ss));
		s->norm[j] = ss > 0.0 ? sqrt(ss) : 1.0;
		double mean = sum / (double)s->n, css = 0.0;
		for (long k = b; k < e; k++)
			css += (A->values[k] - mean) * (A->values[k] - mean);
		css += (double)(s->n - (size_t)(e - b)) * mean * mean;
		s->colss[j] = in->has_intercept ? css : ss;
	}
}

/* Rows i0 .. i1-1 of A~ under the current R (all p x p entries explicit,
 * zeros included, so that the block is structurally of full column rank
 * and SPQR never squeezes its R), and [Q'y; y(i0:i1)] beside it. Advances
 * the column cursors past the block. */
static int build_block(sparse_ws *s, const double *y, size_t i0, size_t i1,
		       cholmod_sparse **blk, cholmod_dense **rhs)
{
	const pmm_regress_csc *A = s->A;
	size_t p = s->p, m = p + (i1 - i0), nnz = p * p;
	for (size_t j = 0; j < p; j++) {
		long k = s->cur[j];
		while (k < A->colptr[j + 1] && (size_t)A->rowind[k] < i1)
			k++;
		nnz += (size_t)(k - s->cur[j]);
	}
	*blk = cholmod_l_allocate_sparse(m, p, nnz, 1, 1, 0, CHOLMOD_REAL, &s->cc);
	*rhs = cholmod_l_allocate_dense(m, 1, m, CHOLMOD_REAL, &s->cc);
	if (!*blk || !*rhs)
		return cc_status(&s->cc);
	SuiteSparse_long *bp = (*blk)->p, *bi = (*blk)->i;
	double *bx = (*blk)->x, *bv = (*rhs)->x;
	SuiteSparse_long at = 0;
	for (size_t j = 0; j < p; j++) {
		bp[j] = at;
		for (size_t i = 0; i < p; i++) {
			bi[at] = (SuiteSparse_long)i;
			bx[at++] = s->rf[i * p + j];
		}
		double d = s->scale[j];
		for (; s->cur[j] < A->colptr[j + 1] &&
		       (size_t)A->rowind[s->cur[j]] < i1; s->cur[j]++) {
			bi[at] = (SuiteSparse_long)(p + (size_t)A->rowind[s->cur[j]] - i0);
			bx[at++] = A->values[s->cur[j]] / d;
		}
	}
	bp[p] = at;
	memcpy(bv, s->cf, p * sizeof *bv);
	memcpy(bv + p, y + i0, (i1 - i0) * sizeof *bv);
	return PMM_OK;
}

/* Replaces R and Q'y by those of one more block of rows: SuiteSparseQR
 * asked for R and C = Q'B only (no H, HPinv, HTau), so the Householder
 * vectors of each front are dropped as soon as they have been applied.
 * Fixed ordering and no rank tolerance: rank is decided once, on the
 * final R (pivot_and_rank). */
static int absorb_block(sparse_ws *s, const double *y, size_t i0, size_t i1)
{
	cholmod_common *cc = &s->cc;
	cholmod_sparse *blk = NULL, *R = NULL;
	cholmod_dense *rhs = NULL, *C = NULL;
	SuiteSparse_long *E = NULL;
	size_t p = s->p;
	int status = build_block(s, y, i0, i1, &blk, &rhs);
	if (status == PMM_OK) {
		SuiteSparse_long r = SuiteSparseQR_C(SPQR_ORDERING_FIXED, SPQR_NO_TOL,
						     (SuiteSparse_long)p, 0, blk, NULL,
						     rhs, NULL, &C, &R, &E, NULL, NULL,
						     NULL, cc);
		status = r < 0 || !R || !C ? cc_status(cc) : PMM_OK;
		if (status == PMM_OK && (R->nrow != p || C->nrow != p))
			status = PMM_EFAILED; /* cannot happen: blk has full structure */
	}
	cholmod_l_free_sparse(&blk, cc);
	cholmod_l_free_dense(&rhs, cc);
	if (status == PMM_OK) {
		const SuiteSparse_long *rp = R->p, *ri = R->i;
		const double *rx = R->x;
		memset(s->rf, 0, p * p * sizeof *s->rf);
		for (size_t k = 0; k < p; k++) {
			size_t j = E ? (size_t)E[k] : k;
			for (SuiteSparse_long q = rp[k]; q < rp[k + 1]; q++)
				s->rf[(size_t)ri[q] * p + j] = rx[q];
		}
		memcpy(s->cf, C->x, p * sizeof *s->cf);
	}
	if (E) /* it has a slot for the column of B as well */
		cholmod_l_free(p + 1, sizeof *E, E, cc);
	cholmod_l_free_sparse(&R, cc);
	cholmod_l_free_dense(&C, cc);
	return status;
}

/* The Q-less QR of A~ by blocks of rows, each stacked under the R of the
 * rows before it. For a stacked design SuiteSparseQR would otherwise make
 * the whole matrix one dense n x (p+1) front (its R is dense: every row
 * meets the intercept), plus a row-form copy of A; by blocks, only one
 * block's front and copy exist at a time. */
/* The same R and Q'y by the row-block Householder QR of regress_tsqr.c:
 * each block of rows of [A~ y] is scattered from the column cursors into a
 * dense block in cache and folded into a dense R. For designs of up to
 * PMM_TSQR_MAX_P_ columns R is dense anyway (every row meets the
 * intercept) and small, and this is several times faster than a sparse
 * factorisation of each block. */
static int factorize_rows(sparse_ws *s, const double *y)
{
	const pmm_regress_csc *A = s->A;
	size_t p = s->p, p1 = p + 1;
	pmm_tsqr_ *t = pmm_tsqr_alloc_(p1);
	if (!t)
		return PMM_ENOMEM;
	for (size_t j = 0; j < p; j++)
		s->cur[j] = A->colptr[j];
	for (size_t i0 = 0; i0 < s->n; i0 += PMM_TSQR_BLOCK_) {
		size_t i1 = i0 + PMM_TSQR_BLOCK_ < s->n ? i0 + PMM_TSQR_BLOCK_ : s->n;
		double *b = pmm_tsqr_rows_(t, i1 - i0);
		for (size_t j = 0; j < p; j++) {
			double inv = 1.0 / s->scale[j]; /* a power of two: exact */
			long k = s->cur[j], e = A->colptr[j + 1];
			for (; k < e && (size_t)A->rowind[k] < i1; k++)
				b[((size_t)A->rowind[k] - i0) * p1 + j] = A->values[k] * inv;
			s->cur[j] = k;
		}
		for (size_t i = i0; i < i1; i++)
			b[(i - i0) * p1 + p] = y[i];
	}
	const double *r = pmm_tsqr_finish_(t);
	for (size_t i = 0; i < p; i++) {
		for (size_t j = 0; j < p; j++)
			s->rf[i * p + j] = j >= i ? r[i * p1 + j] : 0.0;
		s->cf[i] = r[i * p1 + p];
	}
	s->rho = fabs(r[p * p1 + p]);
	pmm_tsqr_free_(t);
	return PMM_OK;
}

static int factorize(sparse_ws *s, const double *y)
{
	s->rho = NAN;
	if (s->p <= PMM_TSQR_MAX_P_)
		return factorize_rows(s, y);
	size_t p = s->p, rows = FRONT_BUDGET / (p + 1);
	rows = rows < 4 * p ? 4 * p : rows;
	for (size_t j = 0; j < p; j++)
		s->cur[j] = s->A->colptr[j];
	int status = PMM_OK;
	for (size_t i0 = 0; i0 < s->n && status == PMM_OK; i0 += rows)
		status = absorb_block(s, y, i0, i0 + rows < s->n ? i0 + rows : s->n);
	return status;
}

/* The rank decision, as the dense engine makes it: Householder QR with
 * column pivoting (GSL) of R F^-1, F the column norms of R (those of A~),
 * so that pivots are those of unit-length columns; the rank counts the
 * pivots |R_kk| > tol |R_00|. Since A~ = Q R, this is the pivoted QR of A~
 * itself. R11 is then scaled back by F (one rounding per entry: the
 * triangle of a matrix within eps of A~ E1), and Q'y goes through the
 * pivoted QR's reflectors. */
static int pivot_and_rank(sparse_ws *s, double tol)
{
	size_t p = s->p;
	gsl_matrix *m = gsl_matrix_alloc(p, p);
	gsl_vector *tau = gsl_vector_alloc(p), *nrm = gsl_vector_alloc(p);
	gsl_permutation *perm = gsl_permutation_alloc(p);
	double *f = malloc(p * sizeof *f);
	int status = m && tau && nrm && perm && f ? PMM_OK : PMM_ENOMEM;
	if (status == PMM_OK) {
		for (size_t j = 0; j < p; j++) {
			double ss = 0.0;
			for (size_t i = 0; i < p; i++)
				ss += s->rf[i * p + j] * s->rf[i * p + j];
			f[j] = ss > 0.0 ? sqrt(ss) : 1.0;
			for (size_t i = 0; i < p; i++)
				gsl_matrix_set(m, i, j, s->rf[i * p + j] / f[j]);
		}
		int signum;
		gsl_vector_view cv = gsl_vector_view_array(s->cf, p);
		if (gsl_linalg_QRPT_decomp(m, tau, perm, &signum, nrm) != GSL_SUCCESS ||
		    gsl_linalg_QR_QTvec(m, tau, &cv.vector) != GSL_SUCCESS)
			status = PMM_EFAILED;
	}
	if (status == PMM_OK) {
		double r00 = fabs(gsl_matrix_get(m, 0, 0));
		size_t rk = 0;
		while (rk < p && r00 > 0.0 && fabs(gsl_matrix_get(m, rk, rk)) > tol * r00)
			rk++;
		s->rank = rk;
		for (size_t k = 0; k < p; k++)
			s->perm[k] = gsl_permutation_get(perm, k);
		s->r11 = calloc(rk ? rk * rk : 1, sizeof *s->r11);
		s->c = malloc(p * sizeof *s->c);
		status = s->r11 && s->c ? PMM_OK : PMM_ENOMEM;
	}
	if (status == PMM_OK) {
		size_t rk = s->rank;
		for (size_t i = 0; i < rk; i++)
			for (size_t k = i; k < rk; k++)
				s->r11[i * rk + k] = gsl_matrix_get(m, i, k) * f[s->perm[k]];
		memcpy(s->c, s->cf, rk * sizeof *s->c);
	}
	gsl_matrix_free(m);
	gsl_vector_free(tau);
	gsl_vector_free(nrm);
	gsl_permutation_free(perm);
	free(f);
	return status;
}

/* Solves R11 u = v in place (back substitution). */
static void solve_r11(const sparse_ws *s, double *v)
{
	size_t rk = s->rank;
	for (size_t k = rk; k-- > 0;) {
		double t = v[k];
		for (size_t m = k + 1; m < rk; m++)
			t -= s->r11[k * rk + m] * v[m];
		v[k] = t / s->r11[k * rk + k];
	}
}

/* Solves R11' u = v in place (forward substitution). */
static void solve_r11t(const sparse_ws *s, double *v)
{
	size_t rk = s->rank;
	for (size_t k = 0; k < rk; k++) {
		double t = v[k];
		for (size_t m = 0; m < k; m++)
			t -= s->r11[m * rk + k] * v[m];
		v[k] = t / s->r11[k * rk + k];
	}
}

/* The first solution b~ = E R11^-1 (Q'y)_1, zero for the aliased
 * columns: backward stable, as from any Householder QR. */
static void first_solution(sparse_ws *s)
{
	solve_r11(s, s->c);
	for (size_t k = 0; k < s->p; k++)
		s->bs[s->perm[k]] = k < s->rank ? s->c[k] : 0.0;
}

/* W = E R^-1: rows of the estimable columns hold R11^-1 (computed column
 * by column by back substitution), rows of the aliased ones stay zero. */
static void inverse_factor(sparse_ws *s)
{
	size_t rk = s->rank, p = s->p;
	double *col = s->c;
	for (size_t m = 0; m < rk; m++) {
		for (size_t k = 0; k < rk; k++)
			col[k] = k == m ? 1.0 : 0.0;
		solve_r11(s, col);
		for (size_t k = 0; k <= m; k++)
			s->w[s->perm[k] * p + m] = col[k];
	}
}

/* Double-double arithmetic (a value hi + lo, |lo| <= ulp(hi) / 2) for the
 * residual and the gradient A~'r. Long double is not enough: at the
 * solution the terms of A~'r cancel to far below their size, and its
 * 64-bit significand leaves Wampler5 at 10 digits; 106 bits leave nothing
 * of that error, on any platform with a correct fma (C99). */
typedef struct dd {
	double hi, lo;
} dd;

/* hi + lo = a + b exactly (Knuth's TwoSum). */
static dd two_sum(double a, double b)
{
	dd r;
	r.hi = a + b;
	double bb = r.hi - a;
	r.lo = (a - (r.hi - bb)) + (b - bb);
	return r;
}

/* x + a b + c, with a b exact (fma) and the sum renormalised. */
static dd dd_add_prod(dd x, double a, double b, double c)
{
	double p = a * b;
	double pe = fma(a, b, -p);
	dd s = two_sum(x.hi, p);
	double lo = s.lo + (x.lo + pe + c);
	dd r;
	r.hi = s.hi + lo;
	r.lo = lo - (r.hi - s.hi);
	return r;
}

/* r = y - A~ b~ in double-double: the residual of the coefficients as
 * they are stored, so that A~'r below sees what is left to fit. */
static void residual_dd(const sparse_ws *s, const double *y, dd *r)
{
	const long *cp = s->A->colptr, *ri = s->A->rowind;
	const double *x = s->A->values;
	for (size_t i = 0; i < s->n; i++) {
		r[i].hi = y[i];
		r[i].lo = 0.0;
	}
	for (size_t j = 0; j < s->p; j++) {
		double b = -s->bs[j] / s->scale[j]; /* exact: a power of two */
		if (b == 0.0)
			continue;
		for (long k = cp[j]; k < cp[j + 1]; k++)
			r[ri[k]] = dd_add_prod(r[ri[k]], x[k], b, 0.0);
	}
}

/* One correction of the semi-normal equations: g = E1' A~' r in
 * double-double, then R11' R11 d = g by two triangular solves,
 * b~ += E1 d. Returns ||d|| / ||b~||. */
static double csne_step(sparse_ws *s, const dd *r, double *d)
{
	const long *cp = s->A->colptr, *ri = s->A->rowind;
	const double *x = s->A->values;
	for (size_t k = 0; k < s->rank; k++) {
		size_t j = s->perm[k];
		dd g = {0.0, 0.0};
		for (long q = cp[j]; q < cp[j + 1]; q++)
			g = dd_add_prod(g, x[q], r[ri[q]].hi, x[q] * r[ri[q]].lo);
		d[k] = (g.hi + g.lo) / s->scale[j];
	}
	solve_r11t(s, d);
	solve_r11(s, d);
	double dn = 0.0, xn = 0.0;
	for (size_t k = 0; k < s->rank; k++) {
		double *b = &s->bs[s->perm[k]];
		*b += d[k];
		dn += d[k] * d[k];
		xn += *b * *b;
	}
	return xn > 0.0 ? sqrt(dn / xn) : 0.0;
}

/* Iterative refinement by corrected semi-normal equations (Bjorck):
 * since R11 is the triangle of a matrix within rounding of A~ E1, each
 * correction shrinks the error by about cond * eps, as the augmented
 * system did with Q; residuals and A~'r in double-double make the fixed
 * point the least-squares solution of the user's data to working
 * precision, even when the residual is large (Wampler4/5). With
 * aliased columns it refines the fit of the estimable ones, whose R11 it
 * has: no Q is needed, so rank deficiency costs the refinement nothing
 * (the augmented system needed a clean [R11; 0] of Q'A). A correction that
 * does not shrink (cond * eps near 1, or rounding noise at convergence)
 * is taken back, so the result is never worse than the first solution. */
static void refine(sparse_ws *s, const double *y, dd *r)
{
	double *d = s->c;
	double last = INFINITY;
	for (int it = 0; s->rank > 0 && it < PMM_REGRESS_REFINE_MAX; it++) {
		residual_dd(s, y, r);
		double step = csne_step(s, r, d);
		if (step >= last) {
			for (size_t k = 0; k < s->rank; k++)
				s->bs[s->perm[k]] -= d[k];
			break;
		}
		if (step <= 4.0 * DBL_EPSILON)
			break;
		last = step;
	}
}

/* Coefficients, aliased flags (the columns pivoted past the rank) and the
 * unscaled (X'X)^-1 = D^-1 W W' D^-1. */
static void fill_core(sparse_ws *s, pmm_regress_result *res)
{
	size_t p = s->p;
	for (size_t k = 0; k < p; k++) {
		size_t j = s->perm[k];
		res->coef[j].aliased = k >= s->rank;
		res->coef[j].value = k >= s->rank ? 0.0 : s->bs[j] / s->scale[j];
	}
	for (size_t a = 0; a < p; a++)
		for (size_t b = a; b < p; b++) {
			double v = 0.0;
			for (size_t k = 0; k < s->rank; k++)
				v += s->w[a * p + k] * s->w[b * p + k];
			v /= s->scale[a] * s->scale[b];
			res->cov_unscaled[a * p + b] = v;
			res->cov_unscaled[b * p + a] = v;
		}
}

/* e = y - A~ b~ in double-double, then rounded; RSS, and the n-vectors
 * if wanted. */
static void residuals(sparse_ws *s, const double *y, dd *r,
		      pmm_regress_result *res)
{
	residual_dd(s, y, r);
	double rss = 0.0;
	for (size_t i = 0; i < s->n; i++) {
		double e = r[i].hi + r[i].lo;
		rss += e * e;
		if (res->resid) {
			res->resid[i] = e;
			res->fitted[i] = (y[i] - r[i].hi) - r[i].lo;
		}
	}
	res->rss = rss;
}

/* h_ii = ||a~_i' W||^2 over blocks of rows: each column keeps a cursor
 * into its (sorted) rows, so one pass over the nonzeros fills a block. */
static int leverages(sparse_ws *s, pmm_regress_result *res)
{
	if (!res->leverage)
		return PMM_OK;
	size_t n = s->n, p = s->p, rk = s->rank;
	double *z = malloc(LEVERAGE_BLOCK * (rk ? rk : 1) * sizeof *z);
	long *cur = malloc(p * sizeof *cur);
	if (!z || !cur) {
		free(z);
		free(cur);
		return PMM_ENOMEM;
	}
	const long *cp = s->A->colptr, *ri = s->A->rowind;
	const double *x = s->A->values;
	for (size_t j = 0; j < p; j++)
		cur[j] = cp[j];
	for (size_t i0 = 0; i0 < n; i0 += LEVERAGE_BLOCK) {
		size_t i1 = i0 + LEVERAGE_BLOCK < n ? i0 + LEVERAGE_BLOCK : n;
		memset(z, 0, (i1 - i0) * rk * sizeof *z);
		for (size_t j = 0; j < p; j++) {
			const double *wj = s->w + j * p;
			for (; cur[j] < cp[j + 1] && (size_t)ri[cur[j]] < i1; cur[j]++) {
				double *zi = z + ((size_t)ri[cur[j]] - i0) * rk;
				double v = x[cur[j]] / s->scale[j];
				for (size_t k = 0; k < rk; k++)
					zi[k] += v * wj[k];
			}
		}
		for (size_t i = i0; i < i1; i++) {
			const double *zi = z + (i - i0) * rk;
			double h = 0.0;
			for (size_t k = 0; k < rk; k++)
				h += zi[k] * zi[k];
			res->leverage[i] = h;
		}
	}
	free(z);
	free(cur);
	return PMM_OK;
}

/* The condition number of X with unit-length columns (as the dense
 * engine): A~ S has them for S = diag(scale / norm), and its E R^-1 is
 * S^-1 W, so cond = sigma_max(S^-1 W) / sigma_min(S^-1 W). W covers the
 * estimable columns only, so a rank-deficient design is reported as
 * infinitely ill-conditioned, as regress.h documents. */
static int condition(sparse_ws *s, pmm_regress_result *res)
{
	if (s->rank < s->p) {
		res->cond = INFINITY;
		return PMM_OK;
	}
	size_t p = s->p;
	gsl_matrix *m = gsl_matrix_alloc(p, p), *v = gsl_matrix_alloc(p, p);
	gsl_vector *sv = gsl_vector_alloc(p), *work = gsl_vector_alloc(p);
	int status = PMM_ENOMEM;
	if (m && v && sv && work) {
		for (size_t i = 0; i < p; i++)
			for (size_t j = 0; j < p; j++)
				gsl_matrix_set(m, i, j, s->w[i * p + j] *
					       s->norm[i] / s->scale[i]);
		status = PMM_EFAILED;
		if (gsl_linalg_SV_decomp(m, v, sv, work) == GSL_SUCCESS) {
			double smin = gsl_vector_get(sv, p - 1);
			res->cond = smin > 0.0 ? gsl_vector_get(sv, 0) / smin : INFINITY;
			status = PMM_OK;
		}
	}
	gsl_matrix_free(m);
	gsl_matrix_free(v);
	gsl_vector_free(sv);
	gsl_vector_free(work);
	return status;
}

/* Dot product of two sorted sparse columns of A. */
static double col_dot(const pmm_regress_csc *a, size_t j, size_t k)
{
	const long *cp = a->colptr, *ri = a->rowind;
	const double *x = a->values;
	long p = cp[j], q = cp[k];
	double s = 0.0;
	while (p < cp[j + 1] && q < cp[k + 1]) {
		if (ri[p] < ri[q])
			p++;
		else if (ri[q] < ri[p])
			q++;
		else
			s += x[p++] * x[q++];
	}
	return s;
}

/* An aliased column's combination of the estimable ones: the least
 * squares coefficients (X1'X1)^-1 X1' x_j = W W' (A~' a~_j), unscaled. */
static int aliasing(sparse_ws *s, pmm_regress_result *res)
{
	size_t p = s->p, na = 0;
	for (size_t j = 0; j < p; j++)
		na += res->coef[j].aliased;
	if (pmm_regress_alloc_aliased_(res, na) != PMM_OK)
		return PMM_ENOMEM;
	double *g = malloc(2 * p * sizeof *g);
	if (!g)
		return PMM_ENOMEM;
	double *u = g + p;
	size_t a = 0;
	for (size_t j = 0; j < p; j++) {
		if (!res->coef[j].aliased)
			continue;
		for (size_t k = 0; k < p; k++)
			g[k] = col_dot(s->A, k, j) / (s->scale[k] * s->scale[j]);
		for (size_t m = 0; m < p; m++) { /* u = W' g */
			u[m] = 0.0;
			for (size_t k = 0; k < p; k++)
				u[m] += s->w[k * p + m] * g[k];
		}
		double *comb = res->alias_comb + a * p;
		for (size_t k = 0; k < p; k++) {
			double c = 0.0;
			for (size_t m = 0; m < p; m++)
				c += s->w[k * p + m] * u[m];
			comb[k] = res->coef[k].aliased ? 0.0 : c * s->scale[j] / s->scale[k];
		}
		res->aliased[a++] = j;
	}
	free(g);
	return PMM_OK;
}

/* The numerical core, after the checks. The double-double residual is
 * the only n-vector of the engine's own, allocated once the factorization
 * has given its memory back. */
static int sparse_core(sparse_ws *s, const pmm_regress_input *in,
		       const pmm_regress_opts_ *o, pmm_regress_result *res)
{
	column_stats(s, in);
	int status = factorize(s, in->y);
	if (status == PMM_OK)
		status = pivot_and_rank(s, o->rank_tol);
	if (status != PMM_OK)
		return status;
	res->rank = s->rank;
	/* the refinement rule needs ||X b|| and ||r||: from Q'y (rotated by
	 * the pivoting) and, after row blocks, rho; SuiteSparseQR's blocks
	 * give no rho (NaN), so those fits are always refined */
	double fit2 = 0.0, res2 = s->rho * s->rho;
	for (size_t k = 0; k < s->p; k++) {
		if (k < s->rank)
			fit2 += s->cf[k] * s->cf[k];
		else
			res2 += s->cf[k] * s->cf[k];
	}
	first_solution(s);
	inverse_factor(s);
	status = condition(s, res);
	if (status != PMM_OK)
		return status;
	dd *r = malloc(s->n * sizeof *r);
	if (!r)
		return PMM_ENOMEM;
	res->refined = pmm_regress_wants_refine_(o->flags, res->cond, fit2, res2);
	if (res->refined)
		refine(s, in->y, r);
	fill_core(s, res);
	residuals(s, in->y, r, res);
	free(r);
	status = leverages(s, res);
	if (status == PMM_OK)
		status = aliasing(s, res);
	return status;
}

int pmm_regress_sparse(const pmm_regress_input *in, pmm_regress_result **out,
		       pmm_error *err)
{
	pmm_regress_opts_ o;
	int status = pmm_regress_begin_(in, out, &o, check_csc, err);
	if (status != PMM_OK)
		return status;

	sparse_ws s;
	memset(&s, 0, sizeof s);
	s.A = in->A;
	s.n = in->n;
	s.p = in->p;
	pmm_regress_result *res = pmm_regress_result_alloc_(in, &o, PMM_REGRESS_SPARSE);
	s.scale = malloc(s.p * sizeof *s.scale);
	s.norm = malloc(s.p * sizeof *s.norm);
	s.colss = malloc(s.p * sizeof *s.colss);
	s.cur = malloc(s.p * sizeof *s.cur);
	s.rf = calloc(s.p * s.p, sizeof *s.rf);
	s.cf = calloc(s.p, sizeof *s.cf);
	s.perm = malloc(s.p * sizeof *s.perm);
	s.w = calloc(s.p * s.p, sizeof *s.w);
	s.bs = calloc(s.p, sizeof *s.bs);
	if (!res || !s.scale || !s.norm || !s.colss || !s.cur || !s.rf || !s.cf ||
	    !s.perm || !s.w || !s.bs) {
		sparse_ws_free(&s);
		return pmm_regress_nomem_(res, in, "sparse fit", err);
	}
	cholmod_l_start(&s.cc);
	s.started = 1;
	s.cc.print = 0; /* the library never prints */
	status = sparse_core(&s, in, &o, res);
	if (status == PMM_OK)
		status = pmm_regress_finish_(res, in->y, s.colss);
	sparse_ws_free(&s);
	return pmm_regress_done_(res, status, "SuiteSparseQR", out, err);
}
