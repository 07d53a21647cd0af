/* The sparse least-squares engine, for stacked multi-mode designs where
 * each row touches only the terms of its mode: SuiteSparseQR's expert C
 * interface (factorize, Q'y, solve) on the design with unit-length columns.
 * (X'X)^-1 comes from W = E R^-1, got by solving R E' W = [I; 0] a few
 * columns at a time so that no dense n x p block is ever held; residuals
 * are recomputed from A (the tail of Q'y is only valid at full rank), and
 * leverages come from W row block by row block. The statistics are those of
 * regress.c, shared with the dense engine. */
#include "regress_private.h"

#include <SuiteSparseQR_C.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Rows per block in the leverage pass, and the most memory (in doubles)
 * the right-hand sides of the W solve may take. */
#define LEVERAGE_BLOCK 2048
#define RHS_BUDGET ((size_t)1 << 22)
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

/* What the sparse fit holds, freed in one place. */
typedef struct sparse_ws {
	cholmod_common cc;
	int started;
	cholmod_sparse *a;         /* scaled copy of the design */
	SuiteSparseQR_C_factorization *qr;
	double *scale;             /* p powers of two near the column norms */
	double *norm;              /* p column norms (1 for a zero column) */
	double *colss;             /* p column SS for VIF */
	double *w;                 /* p x p, row-major: E R^-1 (scaled) */
	double *bs;                /* p scaled coefficients */
	size_t n, p, rank;
} sparse_ws;

static void sparse_ws_free(sparse_ws *s)
{
	if (s->started) {
		SuiteSparseQR_C_free(&s->qr, &s->cc);
		cholmod_l_free_sparse(&s->a, &s->cc);
		cholmod_l_finish(&s->cc);
	}
	free(s->scale);
	free(s->norm);
	free(s->colss);
	free(s->w);
	free(s->bs);
}

/* The failure of a cholmod/SPQR call, as a status. */
static int cc_status(const cholmod_common *cc)
{
	return cc->status == CHOLMOD_OUT_OF_MEMORY ? PMM_ENOMEM : PMM_EFAILED;
}

/* The power of two nearest a column norm (1 for a zero column). Scaling by
 * it is exact, so A~ D = A holds to the last bit and the refinement, which
 * works on A~, refines the user's problem rather than a rounded copy. */
static double pow2_scale(double norm)
{
	if (!(norm > 0.0))
		return 1.0;
	int e;
	double m = frexp(norm, &e); /* norm = m 2^e, m in [0.5, 1) */
	return ldexp(1.0, m >= 0.70710678118654752 ? e : e - 1);
}

/* Copies the design with columns of length in [1/sqrt 2, sqrt 2) into a
 * cholmod matrix, and takes the column sums of squares for VIF on the
 * way. */
static int scaled_copy(sparse_ws *s, const pmm_regress_input *in)
{
	const pmm_regress_csc *A = in->A;
	size_t p = s->p, nnz = (size_t)A->colptr[p];
	s->a = cholmod_l_allocate_sparse(s->n, p, nnz, 1, 1, 0, CHOLMOD_REAL, &s->cc);
	if (!s->a)
		return cc_status(&s->cc);
	SuiteSparse_long *cp = s->a->p, *ri = s->a->i;
	double *x = s->a->x;
	for (size_t j = 0; j <= p; j++)
		cp[j] = A->colptr[j];
	for (size_t j = 0; j < p; j++) {
		long b = A->colptr[j], e = A->colptr[j + 1];
		double ss = 0.0, sum = 0.0;
		for (long k = b; k < e; k++) {
			ss += A->values[k] * A->values[k];
			sum += A->values[k];
		}
		s->scale[j] = pow2_scale(sqrt(ss));
		s->norm[j] = ss > 0.0 ? sqrt(ss) : 1.0;
		double mean = sum / (double)s->n, css = 0.0;
		for (long k = b; k < e; k++) {
			ri[k] = A->rowind[k];
			x[k] = A->values[k] / s->scale[j];
			css += (A->values[k] - mean) * (A->values[k] - mean);
		}
		css += (double)(s->n - (size_t)(e - b)) * mean * mean;
		s->colss[j] = in->has_intercept ? css : ss;
	}
	return PMM_OK;
}

/* b~ = E R^-1 (Q'y)_1: the scaled coefficients. */
static int solve_coefficients(sparse_ws *s, const double *y)
{
	cholmod_dense *yd = cholmod_l_allocate_dense(s->n, 1, s->n, CHOLMOD_REAL, &s->cc);
	if (!yd)
		return cc_status(&s->cc);
	memcpy(yd->x, y, s->n * sizeof *y);
	cholmod_dense *qty = SuiteSparseQR_C_qmult(SPQR_QTX, s->qr, yd, &s->cc);
	cholmod_dense *b = qty ? SuiteSparseQR_C_solve(SPQR_RETX_EQUALS_B, s->qr, qty, &s->cc)
			       : NULL;
	int status = b ? PMM_OK : cc_status(&s->cc);
	if (b)
		memcpy(s->bs, b->x, s->p * sizeof *s->bs);
	cholmod_l_free_dense(&b, &s->cc);
	cholmod_l_free_dense(&qty, &s->cc);
	cholmod_l_free_dense(&yd, &s->cc);
	return status;
}

/* W = E R^-1 from X = E (R \ [I; 0]), c columns of the identity at a
 * time: the right-hand side has n rows, so its width is kept within a
 * fixed memory budget. */
static int solve_w(sparse_ws *s)
{
	size_t n = s->n, p = s->p;
	size_t c = RHS_BUDGET / n;
	c = c < 1 ? 1 : c > p ? p : c;
	cholmod_dense *rhs = cholmod_l_zeros(n, c, CHOLMOD_REAL, &s->cc);
	if (!rhs)
		return cc_status(&s->cc);
	int status = PMM_OK;
	double *rx = rhs->x;
	for (size_t k0 = 0; k0 < p && status == PMM_OK; k0 += c) {
		size_t width = k0 + c <= p ? c : p - k0;
		rhs->ncol = width;
		memset(rx, 0, n * c * sizeof *rx);
		for (size_t t = 0; t < width; t++)
			rx[t * n + (k0 + t)] = 1.0;
		cholmod_dense *x = SuiteSparseQR_C_solve(SPQR_RETX_EQUALS_B, s->qr, rhs, &s->cc);
		if (!x) {
			status = cc_status(&s->cc);
			break;
		}
		const double *xv = x->x;
		for (size_t t = 0; t < width; t++)
			for (size_t j = 0; j < p; j++)
				s->w[j * p + (k0 + t)] = xv[t * x->d + j];
		cholmod_l_free_dense(&x, &s->cc);
	}
	rhs->ncol = c;
	cholmod_l_free_dense(&rhs, &s->cc);
	return status;
}

/* A dense column of cholmod from n doubles (NULL when out of memory). */
static cholmod_dense *dense_copy(const double *v, size_t n, cholmod_common *cc)
{
	cholmod_dense *d = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, cc);
	if (d)
		memcpy(d->x, v, n * sizeof *v);
	return d;
}

/* f = y - r - A~ b~ and g = -A~' r, in extended precision. */
static void refine_rhs(const sparse_ws *s, const double *y, const double *r,
		       long double *fl, double *f, double *g)
{
	const SuiteSparse_long *cp = s->a->p, *ri = s->a->i;
	const double *x = s->a->x;
	for (size_t i = 0; i < s->n; i++)
		fl[i] = (long double)y[i] - r[i];
	for (size_t j = 0; j < s->p; j++) {
		long double gj = 0.0L;
		for (SuiteSparse_long k = cp[j]; k < cp[j + 1]; k++) {
			fl[ri[k]] -= (long double)x[k] * s->bs[j];
			gj -= (long double)x[k] * r[ri[k]];
		}
		g[j] = (double)gj;
	}
	for (size_t i = 0; i < s->n; i++)
		f[i] = (double)fl[i];
}

/* One step of Bjorck's augmented-system refinement, as in the dense
 * engine, with SPQR's operators: h = R^-T E' g, d = Q'f,
 * dx = E R^-1 (d1 - h), dr = Q [h; d2]. Full rank only. Returns
 * ||dx|| / ||x||, or a negative status. */
static double refine_step(sparse_ws *s, const double *y, double *r,
			  long double *fl, double *f, double *g)
{
	cholmod_common *cc = &s->cc;
	size_t rk = s->rank;
	refine_rhs(s, y, r, fl, f, g);
	cholmod_dense *fd = dense_copy(f, s->n, cc), *gd = dense_copy(g, s->p, cc);
	cholmod_dense *d = fd ? SuiteSparseQR_C_qmult(SPQR_QTX, s->qr, fd, cc) : NULL;
	cholmod_dense *h = gd ? SuiteSparseQR_C_solve(SPQR_RTX_EQUALS_ETB, s->qr, gd, cc) : NULL;
	cholmod_dense *dx = NULL, *dr = NULL;
	double out = (double)cc_status(cc);
	if (d && h && h->nrow >= rk && d->nrow >= rk) {
		double *dv = d->x;
		const double *hv = h->x;
		for (size_t k = 0; k < rk; k++)
			dv[k] -= hv[k];
		dx = SuiteSparseQR_C_solve(SPQR_RETX_EQUALS_B, s->qr, d, cc);
		for (size_t k = 0; k < rk; k++)
			dv[k] = hv[k];
		dr = SuiteSparseQR_C_qmult(SPQR_QX, s->qr, d, cc);
	}
	if (dx && dr) {
		const double *dxv = dx->x, *drv = dr->x;
		double dxn = 0.0, xn = 0.0;
		for (size_t j = 0; j < s->p; j++) {
			s->bs[j] += dxv[j];
			dxn += dxv[j] * dxv[j];
			xn += s->bs[j] * s->bs[j];
		}
		for (size_t i = 0; i < s->n; i++)
			r[i] += drv[i];
		out = xn > 0.0 ? sqrt(dxn / xn) : 0.0;
	}
	cholmod_l_free_dense(&fd, cc);
	cholmod_l_free_dense(&gd, cc);
	cholmod_l_free_dense(&d, cc);
	cholmod_l_free_dense(&h, cc);
	cholmod_l_free_dense(&dx, cc);
	cholmod_l_free_dense(&dr, cc);
	return out;
}

/* Iterative refinement of b~ (full rank only: with dead columns SPQR's
 * trailing rows of Q'A are not those of a clean [R11; 0]). */
static int refine(sparse_ws *s, const double *y)
{
	if (s->rank < s->p || s->rank == 0)
		return PMM_OK;
	size_t n = s->n;
	double *r = malloc(n * sizeof *r), *f = malloc(n * sizeof *f);
	double *g = malloc(s->p * sizeof *g);
	long double *fl = malloc(n * sizeof *fl);
	int status = r && f && g && fl ? PMM_OK : PMM_ENOMEM;
	if (status == PMM_OK) {
		/* r = y - A~ b~ to start: the first step's f is then ~0 */
		for (size_t i = 0; i < n; i++)
			r[i] = 0.0;
		refine_rhs(s, y, r, fl, f, g);
		memcpy(r, f, n * sizeof *r);
	}
	double last = INFINITY;
	for (int it = 0; status == PMM_OK && it < PMM_REGRESS_REFINE_MAX; it++) {
		double step = refine_step(s, y, r, fl, f, g);
		if (step < 0.0)
			status = (int)step;
		else if (step <= 4.0 * DBL_EPSILON || step >= last)
			break;
		last = step;
	}
	free(r);
	free(f);
	free(g);
	free(fl);
	return status;
}

/* Coefficients, aliased flags (a zero row of W: SPQR left the column out)
 * and the unscaled (X'X)^-1 = D^-1 W W' D^-1. */
static void fill_core(sparse_ws *s, pmm_regress_result *res)
{
	size_t p = s->p;
	for (size_t j = 0; j < p; j++) {
		int zero = 1;
		for (size_t k = 0; k < p && zero; k++)
			zero = s->w[j * p + k] == 0.0;
		res->coef[j].aliased = zero;
		res->coef[j].value = zero ? 0.0 : s->bs[j] / s->scale[j];
	}
	for (size_t a = 0; a < p; a++)
		for (size_t b = a; b < p; b++) {
			double v = 0.0;
			for (size_t k = 0; k < p; k++)
				v += s->w[a * p + k] * s->w[b * p + k];
			v /= s->scale[a] * s->scale[b];
			res->cov_unscaled[a * p + b] = v;
			res->cov_unscaled[b * p + a] = v;
		}
}

/* e = y - A~ b~ by cholmod_l_sdmult; RSS, and the n-vectors if wanted. */
static int residuals(sparse_ws *s, const double *y, pmm_regress_result *res)
{
	cholmod_dense *e = cholmod_l_allocate_dense(s->n, 1, s->n, CHOLMOD_REAL, &s->cc);
	cholmod_dense *b = cholmod_l_allocate_dense(s->p, 1, s->p, CHOLMOD_REAL, &s->cc);
	int status = e && b ? PMM_OK : cc_status(&s->cc);
	if (status == PMM_OK) {
		memcpy(e->x, y, s->n * sizeof *y);
		memcpy(b->x, s->bs, s->p * sizeof *s->bs);
		double minus1[2] = {-1.0, 0.0}, one[2] = {1.0, 0.0};
		if (!cholmod_l_sdmult(s->a, 0, minus1, one, b, e, &s->cc))
			status = cc_status(&s->cc);
	}
	if (status == PMM_OK) {
		const double *ev = e->x;
		double rss = 0.0;
		for (size_t i = 0; i < s->n; i++) {
			rss += ev[i] * ev[i];
			if (res->resid) {
				res->resid[i] = ev[i];
				res->fitted[i] = y[i] - ev[i];
			}
		}
		res->rss = rss;
	}
	cholmod_l_free_dense(&e, &s->cc);
	cholmod_l_free_dense(&b, &s->cc);
	return status;
}

/* h_ii = ||a~_i' W||^2 over blocks of rows: each column keeps a cursor
 * into its (sorted) rows, so one pass over the nonzeros fills a block. */
static int leverages(sparse_ws *s, pmm_regress_result *res)
{
	if (!res->leverage)
		return PMM_OK;
	size_t n = s->n, p = s->p;
	double *z = malloc(LEVERAGE_BLOCK * p * sizeof *z);
	long *cur = malloc(p * sizeof *cur);
	if (!z || !cur) {
		free(z);
		free(cur);
		return PMM_ENOMEM;
	}
	const SuiteSparse_long *cp = s->a->p, *ri = s->a->i;
	const double *x = s->a->x;
	for (size_t j = 0; j < p; j++)
		cur[j] = cp[j];
	for (size_t i0 = 0; i0 < n; i0 += LEVERAGE_BLOCK) {
		size_t i1 = i0 + LEVERAGE_BLOCK < n ? i0 + LEVERAGE_BLOCK : n;
		memset(z, 0, (i1 - i0) * p * sizeof *z);
		for (size_t j = 0; j < p; j++) {
			const double *wj = s->w + j * p;
			for (; cur[j] < cp[j + 1] && (size_t)ri[cur[j]] < i1; cur[j]++) {
				double *zi = z + ((size_t)ri[cur[j]] - i0) * p;
				double v = x[cur[j]];
				for (size_t k = 0; k < p; k++)
					zi[k] += v * wj[k];
			}
		}
		for (size_t i = i0; i < i1; i++) {
			const double *zi = z + (i - i0) * p;
			double h = 0.0;
			for (size_t k = 0; k < p; k++)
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
 * S^-1 W, so cond = sigma_max(S^-1 W) / sigma_min(S^-1 W). Without R at
 * hand, a rank-deficient design is reported as infinitely ill-conditioned. */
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

/* Dot product of two sorted sparse columns of A~. */
static double col_dot(const cholmod_sparse *a, size_t j, size_t k)
{
	const SuiteSparse_long *cp = a->p, *ri = a->i;
	const double *x = a->x;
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
			g[k] = col_dot(s->a, k, j);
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

static int sparse_core(sparse_ws *s, const pmm_regress_input *in,
		       const pmm_regress_opts_ *o, pmm_regress_result *res)
{
	int status = scaled_copy(s, in);
	if (status != PMM_OK)
		return status;
	/* columns have norms within a factor sqrt 2 of 1, so SPQR's
	 * absolute column-norm tolerance is (nearly) the relative rule of
	 * the dense engine */
	s->qr = SuiteSparseQR_C_factorize(SPQR_ORDERING_DEFAULT, o->rank_tol, s->a, &s->cc);
	if (!s->qr)
		return cc_status(&s->cc);
	s->rank = (size_t)s->cc.SPQR_istat[4];
	res->rank = s->rank;
	status = solve_coefficients(s, in->y);
	if (status == PMM_OK && !(o->flags & PMM_REGRESS_NO_REFINE))
		status = refine(s, in->y);
	if (status == PMM_OK)
		status = solve_w(s);
	if (status != PMM_OK)
		return status;
	fill_core(s, res);
	status = residuals(s, in->y, res);
	if (status == PMM_OK)
		status = leverages(s, res);
	if (status == PMM_OK)
		status = condition(s, res);
	if (status == PMM_OK)
		status = aliasing(s, res);
	return status;
}

int pmm_regress_sparse(const pmm_regress_input *in, pmm_regress_result **out,
		       pmm_error *err)
{
	if (!out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL result pointer");
	*out = NULL;
	pmm_regress_opts_ o;
	int status = pmm_regress_check_common_(in, &o, err);
	if (status != PMM_OK)
		return status;
	if (!in->A)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL sparse design A");
	status = check_csc(in, err);
	if (status != PMM_OK)
		return status;
	pmm_gsl_quiet();

	sparse_ws s;
	memset(&s, 0, sizeof s);
	s.n = in->n;
	s.p = in->p;
	pmm_regress_result *res = pmm_regress_result_alloc_(in, &o, PMM_REGRESS_SPARSE);
	s.scale = malloc(s.p * sizeof *s.scale);
	s.norm = malloc(s.p * sizeof *s.norm);
	s.colss = malloc(s.p * sizeof *s.colss);
	s.w = calloc(s.p * s.p, sizeof *s.w);
	s.bs = calloc(s.p, sizeof *s.bs);
	if (!res || !s.scale || !s.norm || !s.colss || !s.w || !s.bs) {
		sparse_ws_free(&s);
		pmm_regress_result_free(res);
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0,
				     "regress: out of memory for a %zu x %zu sparse fit",
				     in->n, in->p);
	}
	cholmod_l_start(&s.cc);
	s.started = 1;
	s.cc.print = 0; /* the library never prints */
	status = sparse_core(&s, in, &o, res);
	if (status == PMM_OK)
		status = pmm_regress_finish_(res, in->y, s.colss);
	sparse_ws_free(&s);
	if (status != PMM_OK && status != PMM_ESINGULAR) {
		pmm_regress_result_free(res);
		return pmm_error_set(err, status, NULL, 0, 0,
				     "regress: %s in SuiteSparseQR", pmm_strerror(status));
	}
	if (status == PMM_ESINGULAR)
		pmm_error_set(err, status, NULL, 0, 0,
			      "regress: rank %zu < %zu columns (%zu aliased)",
			      res->rank, res->ncol, res->n_aliased);
	*out = res;
	return status;
}
