/* The dense least-squares engine: GSL's Householder QR with column
 * pivoting, applied to the design after scaling every column to unit
 * 2-norm. The scaling makes the rank decision independent of the units of
 * the terms (v, v^3 and delta differ by orders of magnitude in a PMM
 * design), and the pivoting puts the dependent columns last, where R's
 * trailing block names them and R12 gives their combination. X'X is never
 * formed: (X'X)^-1 = P D^-1 R^-1 R^-T D^-1 P' comes from the inverse of the
 * triangle. */
#include "regress_private.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Refinement steps at most; each gains about -log10(cond * eps) digits. */
#define PMM_REGRESS_REFINE_MAX 10
/* Everything the dense fit allocates, sized from n and p up front. */
typedef struct dense_ws {
	size_t n, p, rank;
	gsl_matrix *qr;       /* n x p: scaled X, then its packed QR */
	gsl_vector *tau;      /* p Householder coefficients */
	gsl_vector *norm;     /* p, QRPT scratch */
	gsl_vector *qty;      /* n: Q'y, then scratch for Q e_k */
	gsl_permutation *perm;
	double *scale;        /* p column 2-norms d_j */
	double *rinv;         /* p x p: R11^-1 in its leading rank x rank */
	double *colss;        /* p: column SS for VIF */
} dense_ws;

static void dense_ws_free(dense_ws *w)
{
	gsl_matrix_free(w->qr);
	gsl_vector_free(w->tau);
	gsl_vector_free(w->norm);
	gsl_vector_free(w->qty);
	gsl_permutation_free(w->perm);
	free(w->scale);
	free(w->rinv);
	free(w->colss);
}

static int dense_ws_alloc(dense_ws *w, size_t n, size_t p)
{
	memset(w, 0, sizeof *w);
	w->n = n;
	w->p = p;
	w->qr = gsl_matrix_alloc(n, p);
	w->tau = gsl_vector_alloc(p);
	w->norm = gsl_vector_alloc(p);
	w->qty = gsl_vector_alloc(n);
	w->perm = gsl_permutation_alloc(p);
	w->scale = malloc(p * sizeof *w->scale);
	w->rinv = calloc(p * p, sizeof *w->rinv);
	w->colss = malloc(p * sizeof *w->colss);
	if (!w->qr || !w->tau || !w->norm || !w->qty || !w->perm ||
	    !w->scale || !w->rinv || !w->colss) {
		dense_ws_free(w);
		return PMM_ENOMEM;
	}
	return PMM_OK;
}

/* The design given, finite values, and an intercept column that really is
 * a constant. */
static int check_design(const pmm_regress_input *in, pmm_error *err)
{
	if (!in->X)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL design X");
	size_t n = in->n, p = in->p;
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < p; j++)
			if (!isfinite(in->X[i * p + j]))
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "regress: X[%zu][%zu] is not finite", i, j);
	if (in->has_intercept) {
		size_t c = in->intercept_col;
		double v0 = in->X[c];
		for (size_t i = 0; i < n; i++)
			if (in->X[i * p + c] != v0 || v0 == 0.0)
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "regress: intercept column %zu is not a nonzero constant (row %zu)",
						     c, i);
	}
	return PMM_OK;
}

/* Copies X into the workspace with unit-length columns. A zero column
 * keeps scale 1: it stays zero and the QR reports it as aliased. */
static void scale_columns(dense_ws *w, const pmm_regress_input *in)
{
	size_t n = w->n, p = w->p;
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < p; j++)
			gsl_matrix_set(w->qr, i, j, in->X[i * p + j]);
	for (size_t j = 0; j < p; j++) {
		gsl_vector_view col = gsl_matrix_column(w->qr, j);
		double d = gsl_blas_dnrm2(&col.vector);
		w->scale[j] = d > 0.0 ? d : 1.0;
		gsl_vector_scale(&col.vector, 1.0 / w->scale[j]);
		w->colss[j] = in->has_intercept
				      ? pmm_regress_css_(in->X + j, n, p)
				      : pmm_regress_uss_(in->X + j, n, p);
	}
}

/* The numerical rank: pivots |R_kk| are non-increasing, so count those
 * above tol * |R_00|. */
static size_t qr_rank(const gsl_matrix *qr, size_t p, double tol)
{
	double r00 = fabs(gsl_matrix_get(qr, 0, 0));
	size_t r = 0;
	while (r < p && r00 > 0.0 && fabs(gsl_matrix_get(qr, r, r)) > tol * r00)
		r++;
	return r;
}

/* R11^-1 (rank x rank, upper) by column-wise back substitution. */
static void invert_r11(dense_ws *w)
{
	size_t r = w->rank, p = w->p;
	for (size_t c = 0; c < r; c++) {
		w->rinv[c * p + c] = 1.0 / gsl_matrix_get(w->qr, c, c);
		for (size_t k = c; k-- > 0;) {
			double s = 0.0;
			for (size_t m = k + 1; m <= c; m++)
				s += gsl_matrix_get(w->qr, k, m) * w->rinv[m * p + c];
			w->rinv[k * p + c] = -s / gsl_matrix_get(w->qr, k, k);
		}
	}
}

/* Coefficients b = P D^-1 R11^-1 (Q'y)_1, zero for aliased columns. */
static void coefficients(dense_ws *w, pmm_regress_result *res)
{
	size_t r = w->rank, p = w->p;
	for (size_t k = 0; k < p; k++) {
		size_t j = gsl_permutation_get(w->perm, k);
		res->coef[j].aliased = k >= r;
		if (k >= r) {
			res->coef[j].value = 0.0;
			continue;
		}
		double s = 0.0;
		for (size_t m = k; m < r; m++)
			s += w->rinv[k * p + m] * gsl_vector_get(w->qty, m);
		res->coef[j].value = s / w->scale[j];
	}
}

/* (X'X)^-1 of the estimable columns: (R11^-1 R11^-T) mapped back through
 * the pivoting and the column scales. */
static void covariance(dense_ws *w, pmm_regress_result *res)
{
	size_t r = w->rank, p = w->p;
	for (size_t a = 0; a < r; a++) {
		size_t ja = gsl_permutation_get(w->perm, a);
		for (size_t b = a; b < r; b++) {
			size_t jb = gsl_permutation_get(w->perm, b);
			double s = 0.0;
			for (size_t m = b; m < r; m++)
				s += w->rinv[a * p + m] * w->rinv[b * p + m];
			s /= w->scale[ja] * w->scale[jb];
			res->cov_unscaled[ja * p + jb] = s;
			res->cov_unscaled[jb * p + ja] = s;
		}
	}
}

/* y - X b in extended precision, then rounded: explicit residuals (the
 * tail of Q'y is valid only at full rank), accurate even for exact fits. */
static void residuals(const pmm_regress_input *in, pmm_regress_result *res)
{
	size_t n = in->n, p = in->p;
	double rss = 0.0;
	for (size_t i = 0; i < n; i++) {
		const double *x = in->X + i * p;
		long double f = 0.0L;
		for (size_t j = 0; j < p; j++)
			f += (long double)x[j] * res->coef[j].value;
		double e = (double)((long double)in->y[i] - f);
		rss += e * e;
		if (res->resid) {
			res->fitted[i] = (double)f;
			res->resid[i] = e;
		}
	}
	res->rss = rss;
}

/* Solves R11' h = g (forward substitution). */
static void solve_r11_transposed(const dense_ws *w, const double *g, double *h)
{
	for (size_t k = 0; k < w->rank; k++) {
		double s = g[k];
		for (size_t m = 0; m < k; m++)
			s -= gsl_matrix_get(w->qr, m, k) * h[m];
		h[k] = s / gsl_matrix_get(w->qr, k, k);
	}
}

/* One step of Bjorck's refinement of the augmented system
 * [I X1; X1' 0] [r; x] = [y; 0] in scaled, pivoted coordinates:
 *   f = y - r - X1 x and g = -X1' r in extended precision,
 *   h = R11^-T g, d = Q'f, dx = R11^-1 (d1 - h), dr = Q [h; d2].
 * Refining r as well as x is what removes the cond^2 * |r| term of the
 * least-squares error (Wampler4/5: big residuals). Returns ||dx|| / ||x||. */
static double refine_step(dense_ws *w, const pmm_regress_input *in,
			  double *x, double *r, double *g, long double *gl,
			  double *h)
{
	size_t n = w->n, p = w->p, rk = w->rank;
	for (size_t j = 0; j < p; j++)
		g[j] = 0.0;
	for (size_t k = 0; k < rk; k++) {
		size_t j = gsl_permutation_get(w->perm, k);
		g[j] = x[k] / w->scale[j]; /* b, in the user's columns */
	}
	for (size_t k = 0; k < rk; k++)
		gl[k] = 0.0L;
	for (size_t i = 0; i < n; i++) {
		const double *xi = in->X + i * p;
		long double f = (long double)in->y[i] - r[i];
		for (size_t j = 0; j < p; j++)
			f -= (long double)xi[j] * g[j];
		gsl_vector_set(w->qty, i, (double)f);
		for (size_t k = 0; k < rk; k++)
			gl[k] -= (long double)xi[gsl_permutation_get(w->perm, k)] * r[i];
	}
	for (size_t k = 0; k < rk; k++)
		g[k] = (double)(gl[k] / w->scale[gsl_permutation_get(w->perm, k)]);
	solve_r11_transposed(w, g, h);
	gsl_linalg_QR_QTvec(w->qr, w->tau, w->qty);
	double dxn = 0.0, xn = 0.0;
	for (size_t k = 0; k < rk; k++) {
		double s = 0.0;
		for (size_t m = k; m < rk; m++)
			s += w->rinv[k * p + m] * (gsl_vector_get(w->qty, m) - h[m]);
		x[k] += s;
		dxn += s * s;
		xn += x[k] * x[k];
	}
	for (size_t k = 0; k < rk; k++)
		gsl_vector_set(w->qty, k, h[k]);
	gsl_linalg_QR_Qvec(w->qr, w->tau, w->qty);
	for (size_t i = 0; i < n; i++)
		r[i] += gsl_vector_get(w->qty, i);
	return xn > 0.0 ? sqrt(dxn / xn) : 0.0;
}

/* Iterative refinement of the coefficients from the first QR solution;
 * it converges while cond * eps < 1 (Filip: cond 5e9). */
static int refine(dense_ws *w, const pmm_regress_input *in,
		  pmm_regress_result *res)
{
	size_t n = w->n, p = w->p, rk = w->rank;
	if (rk == 0)
		return PMM_OK;
	double *x = malloc(rk * sizeof *x);
	double *r = malloc(n * sizeof *r);
	double *g = malloc(p * sizeof *g);
	long double *gl = malloc(rk * sizeof *gl);
	double *h = malloc(rk * sizeof *h);
	if (!x || !r || !g || !gl || !h) {
		free(x); free(r); free(g); free(gl); free(h);
		return PMM_ENOMEM;
	}
	for (size_t k = 0; k < rk; k++) {
		size_t j = gsl_permutation_get(w->perm, k);
		x[k] = res->coef[j].value * w->scale[j];
	}
	for (size_t i = 0; i < n; i++) {
		long double f = 0.0L;
		for (size_t j = 0; j < p; j++)
			f += (long double)in->X[i * p + j] * res->coef[j].value;
		r[i] = (double)((long double)in->y[i] - f);
	}
	double last = INFINITY;
	for (int it = 0; it < PMM_REGRESS_REFINE_MAX; it++) {
		double step = refine_step(w, in, x, r, g, gl, h);
		if (step <= 4.0 * DBL_EPSILON || step >= last)
			break;
		last = step;
	}
	for (size_t k = 0; k < rk; k++) {
		size_t j = gsl_permutation_get(w->perm, k);
		res->coef[j].value = x[k] / w->scale[j];
	}
	free(x); free(r); free(g); free(gl); free(h);
	return PMM_OK;
}

/* h_ii = ||row i of Q1||^2, accumulating one column Q e_k at a time so
 * that Q1 (n x rank) is never stored. Q e_k = H_0 ... H_k e_k, since the
 * later reflectors leave e_k alone: half the work of a full Q v. */
static int leverages(dense_ws *w, pmm_regress_result *res)
{
	if (!res->leverage)
		return PMM_OK;
	size_t n = w->n;
	for (size_t k = 0; k < w->rank; k++) {
		gsl_vector_set_basis(w->qty, k);
		for (size_t j = k + 1; j-- > 0;) {
			gsl_vector_const_view h =
				gsl_matrix_const_subcolumn(w->qr, j, j, n - j);
			gsl_vector_view v = gsl_vector_subvector(w->qty, j, n - j);
			if (gsl_linalg_householder_hv(gsl_vector_get(w->tau, j),
						      &h.vector, &v.vector) != GSL_SUCCESS)
				return PMM_EFAILED;
		}
		for (size_t i = 0; i < n; i++) {
			double q = gsl_vector_get(w->qty, i);
			res->leverage[i] += q * q;
		}
	}
	return PMM_OK;
}

/* Condition number of the column-scaled X from the singular values of its
 * whole triangle R (pivoting does not change them). */
static int condition(dense_ws *w, pmm_regress_result *res)
{
	size_t p = w->p;
	gsl_matrix *r = gsl_matrix_calloc(p, p);
	gsl_matrix *v = gsl_matrix_alloc(p, p);
	gsl_vector *s = gsl_vector_alloc(p);
	gsl_vector *work = gsl_vector_alloc(p);
	int status = PMM_ENOMEM;
	if (r && v && s && work) {
		for (size_t i = 0; i < p; i++)
			for (size_t j = i; j < p; j++)
				gsl_matrix_set(r, i, j, gsl_matrix_get(w->qr, i, j));
		status = PMM_EFAILED;
		if (gsl_linalg_SV_decomp(r, v, s, work) == GSL_SUCCESS) {
			double smax = gsl_vector_get(s, 0);
			double smin = gsl_vector_get(s, p - 1);
			res->cond = smin > 0.0 ? smax / smin : INFINITY;
			status = PMM_OK;
		}
	}
	gsl_matrix_free(r);
	gsl_matrix_free(v);
	gsl_vector_free(s);
	gsl_vector_free(work);
	return status;
}

/* Each aliased column (pivot position k >= rank) is, to within the rank
 * tolerance, X1 R11^-1 R12[:,k] in scaled terms; undo the scales to give
 * it in the user's columns. */
static int aliasing(dense_ws *w, pmm_regress_result *res)
{
	size_t r = w->rank, p = w->p;
	if (pmm_regress_alloc_aliased_(res, p - r) != PMM_OK)
		return PMM_ENOMEM;
	for (size_t k = r; k < p; k++) {
		size_t j = gsl_permutation_get(w->perm, k);
		double *comb = res->alias_comb + (k - r) * p;
		res->aliased[k - r] = j;
		for (size_t m = 0; m < r; m++) {
			double s = 0.0;
			for (size_t l = m; l < r; l++)
				s += w->rinv[m * p + l] * gsl_matrix_get(w->qr, l, k);
			size_t jm = gsl_permutation_get(w->perm, m);
			comb[jm] = s * w->scale[j] / w->scale[jm];
		}
	}
	return PMM_OK;
}

/* ---- the fast path: R from row blocks, then the p x p problem ----
 *
 * The tall-skinny QR (regress_tsqr.c) gives R of the column-scaled [X y]
 * without pivoting; GSL's pivoted QR of that p x p R then makes the rank
 * decision the full path would make (X and R have the same Gram matrix, so
 * the same pivots), and every statistic follows from the small triangle.
 * The leverages are h_ii = ||x_i D^-1 P R11^-1||^2, row by row. */

/* Column 2-norms (scale), column SS for VIF, by rows. */
static int column_stats(const pmm_regress_input *in, double *scale, double *colss)
{
	size_t n = in->n, p = in->p;
	double *sum = calloc(p, sizeof *sum);
	if (!sum)
		return PMM_ENOMEM;
	for (size_t j = 0; j < p; j++)
		scale[j] = 0.0;
	for (size_t i = 0; i < n; i++) {
		const double *x = in->X + i * p;
		for (size_t j = 0; j < p; j++) {
			sum[j] += x[j];
			scale[j] += x[j] * x[j];
		}
	}
	if (in->has_intercept) { /* two-pass SS about the mean */
		for (size_t j = 0; j < p; j++) {
			sum[j] /= (double)n;
			colss[j] = 0.0;
		}
		for (size_t i = 0; i < n; i++) {
			const double *x = in->X + i * p;
			for (size_t j = 0; j < p; j++) {
				double d = x[j] - sum[j];
				colss[j] += d * d;
			}
		}
	} else {
		memcpy(colss, scale, p * sizeof *colss);
	}
	for (size_t j = 0; j < p; j++)
		scale[j] = scale[j] > 0.0 ? sqrt(scale[j]) : 1.0;
	free(sum);
	return PMM_OK;
}

/* Residuals in double (the fit is well conditioned here), and the
 * leverages h_ii = ||u_i R11^-1||^2 where u_i is row i scaled and in pivot
 * order: a row times the upper triangle, axpy by axpy. The rows are those
 * of X (n x ld); map, when not NULL, says which of its columns the fit's
 * columns are. */
static int fast_rows(const pmm_regress_input *in, const double *X, size_t ld,
		     const size_t *map, const dense_ws *w, pmm_regress_result *res)
{
	size_t n = in->n, p = in->p, r = w->rank;
	double *b = malloc(p * sizeof *b);
	size_t *col = malloc((r ? r : 1) * sizeof *col);
	double *inv = malloc((r ? r : 1) * sizeof *inv);
	double *u = malloc((r ? r : 1) * sizeof *u), *z = malloc((r ? r : 1) * sizeof *z);
	if (!b || !col || !inv || !u || !z) {
		free(b); free(col); free(inv); free(u); free(z);
		return PMM_ENOMEM;
	}
	for (size_t j = 0; j < p; j++)
		b[j] = res->coef[j].value;
	for (size_t k = 0; k < r; k++) {
		size_t j = gsl_permutation_get(w->perm, k);
		col[k] = map ? map[j] : j;
		inv[k] = 1.0 / w->scale[j];
	}
	double rss = 0.0;
	for (size_t i = 0; i < n; i++) {
		const double *x = X + i * ld;
		double f = 0.0;
		if (map)
			for (size_t j = 0; j < p; j++)
				f += x[map[j]] * b[j];
		else
			for (size_t j = 0; j < p; j++)
				f += x[j] * b[j];
		double e = in->y[i] - f;
		rss += e * e;
		if (!res->resid)
			continue;
		res->fitted[i] = f;
		res->resid[i] = e;
		for (size_t k = 0; k < r; k++) {
			u[k] = x[col[k]] * inv[k];
			z[k] = 0.0;
		}
		for (size_t k = 0; k < r; k++) {
			const double uk = u[k], *wk = w->rinv + k * p;
			for (size_t c = k; c < r; c++)
				z[c] += uk * wk[c];
		}
		double h = 0.0;
		for (size_t c = 0; c < r; c++)
			h += z[c] * z[c];
		res->leverage[i] = h;
	}
	res->rss = rss;
	free(b); free(col); free(inv); free(u); free(z);
	return PMM_OK;
}

/* ||X b||^2 and ||r||^2 from the rotated Q'y of the p x p problem (qty:
 * p values) and the norm rho of the residual of the row blocks. */
static void fit_norms(const dense_ws *w, double rho, double *fit2, double *res2)
{
	*fit2 = 0.0;
	*res2 = rho * rho;
	for (size_t k = 0; k < w->p; k++) {
		double q = gsl_vector_get(w->qty, k);
		if (k < w->rank)
			*fit2 += q * q;
		else
			*res2 += q * q;
	}
}

/* 1 when the refinement rule will refine whatever the singular values of
 * r ((p+1) x (p+1), columns of unit length): a cheap test that saves the
 * pivoted QR and the SVD of a fit that goes to the full path anyway. The
 * triangle's columns have unit length, so sigma_max >= 1 (to rounding:
 * 0.99 is the margin), and sigma_min <= min |r_ii| (an eigenvalue), so
 * cond >= 0.99 / min |r_ii|; the rule's eta grows with cond. */
static int surely_refined(const double *r, size_t p, double rho, unsigned flags)
{
	if (flags & PMM_REGRESS_NO_REFINE)
		return 0;
	double dmin = INFINITY, fit2 = 0.0;
	for (size_t i = 0; i < p; i++) {
		dmin = fmin(dmin, fabs(r[i * (p + 1) + i]));
		fit2 += r[i * (p + 1) + p] * r[i * (p + 1) + p];
	}
	if (!(dmin > 0.0) || !(fit2 > 0.0))
		return 0; /* the rule decides after the rank decision */
	double c = 0.99 / dmin;
	return DBL_EPSILON * (c + c * c * rho / sqrt(fit2)) > PMM_REGRESS_REFINE_ETA_;
}

/* The fast path from the triangle r of [X D^-1, y] ((p+1) x (p+1), the
 * layout of pmm_tsqr_finish_; w->scale and w->colss filled): fills res, or
 * sets *refine when the rule asks for the full path (then res is left for
 * it to overwrite). The rows are those of X (n x ld), through map when not
 * NULL (fast_rows). */
static int fast_from_triangle(dense_ws *w, const pmm_regress_input *in, const double *X,
			      size_t ld, const size_t *map, const double *r,
			      const pmm_regress_opts_ *o, pmm_regress_result *res, int *refine)
{
	size_t p = in->p;
	*refine = 0;
	for (size_t i = 0; i < p; i++) {
		for (size_t j = 0; j < p; j++)
			gsl_matrix_set(w->qr, i, j, j >= i ? r[i * (p + 1) + j] : 0.0);
		gsl_vector_set(w->qty, i, r[i * (p + 1) + p]);
	}
	double rho = fabs(r[p * (p + 1) + p]);
	if (surely_refined(r, p, rho, o->flags)) {
		*refine = 1;
		return PMM_OK;
	}
	int status, signum;
	if (gsl_linalg_QRPT_decomp(w->qr, w->tau, w->perm, &signum, w->norm) != GSL_SUCCESS ||
	    gsl_linalg_QR_QTvec(w->qr, w->tau, w->qty) != GSL_SUCCESS)
		return PMM_EFAILED;
	w->rank = qr_rank(w->qr, p, o->rank_tol);
	res->rank = w->rank;
	status = condition(w, res);
	if (status != PMM_OK)
		return status;
	double fit2, res2;
	fit_norms(w, rho, &fit2, &res2);
	if (pmm_regress_wants_refine_(o->flags, res->cond, fit2, res2)) {
		*refine = 1;
		return PMM_OK;
	}
	invert_r11(w);
	coefficients(w, res);
	covariance(w, res);
	status = fast_rows(in, X, ld, map, w, res);
	if (status == PMM_OK)
		status = aliasing(w, res);
	return status;
}

/* Fills res by the fast path: R from the row blocks, then
 * fast_from_triangle. */
static int dense_fast(dense_ws *w, const pmm_regress_input *in, const pmm_regress_opts_ *o,
		      pmm_regress_result *res, int *refine)
{
	size_t p = in->p;
	*refine = 0;
	int status = column_stats(in, w->scale, w->colss);
	if (status != PMM_OK)
		return status;
	double *inv = malloc(p * sizeof *inv);
	pmm_tsqr_ *t = pmm_tsqr_alloc_(p + 1);
	if (!inv || !t) {
		free(inv);
		pmm_tsqr_free_(t);
		return PMM_ENOMEM;
	}
	for (size_t j = 0; j < p; j++)
		inv[j] = 1.0 / w->scale[j];
	pmm_tsqr_dense_(t, in->X, in->y, in->n, inv);
	status = fast_from_triangle(w, in, in->X, p, NULL, pmm_tsqr_finish_(t), o, res, refine);
	pmm_tsqr_free_(t);
	free(inv);
	return status;
}

/* The numerical core, after the checks: QR, then every engine output. */
static int dense_core(dense_ws *w, const pmm_regress_input *in,
		      const pmm_regress_opts_ *o, pmm_regress_result *res)
{
	int signum;
	scale_columns(w, in);
	if (gsl_linalg_QRPT_decomp(w->qr, w->tau, w->perm, &signum, w->norm) !=
	    GSL_SUCCESS)
		return PMM_EFAILED;
	w->rank = qr_rank(w->qr, w->p, o->rank_tol);
	res->rank = w->rank;
	for (size_t i = 0; i < w->n; i++)
		gsl_vector_set(w->qty, i, in->y[i]);
	if (gsl_linalg_QR_QTvec(w->qr, w->tau, w->qty) != GSL_SUCCESS)
		return PMM_EFAILED;
	invert_r11(w);
	coefficients(w, res);
	covariance(w, res);
	int status = PMM_OK;
	if (!(o->flags & PMM_REGRESS_NO_REFINE)) {
		status = refine(w, in, res);
		res->refined = 1;
	}
	if (status != PMM_OK)
		return status;
	residuals(in, res);
	status = leverages(w, res);
	if (status == PMM_OK)
		status = condition(w, res);
	if (status == PMM_OK)
		status = aliasing(w, res);
	return status;
}

int pmm_regress_dense(const pmm_regress_input *in, pmm_regress_result **out,
		      pmm_error *err)
{
	pmm_regress_opts_ o;
	int status = pmm_regress_begin_(in, out, &o, check_design, err);
	if (status != PMM_OK)
		return status;

	dense_ws w;
	pmm_regress_result *res = pmm_regress_result_alloc_(in, &o, PMM_REGRESS_DENSE);
	int refine_it = 0;
	if (!res || dense_ws_alloc(&w, in->p, in->p) != PMM_OK)
		return pmm_regress_nomem_(res, in, "fit", err);
	if ((o.flags & PMM_REGRESS_ALWAYS_REFINE) && !(o.flags & PMM_REGRESS_NO_REFINE))
		refine_it = 1; /* the fast path would only find that out */
	else
		status = dense_fast(&w, in, &o, res, &refine_it);
	if (status == PMM_OK && refine_it) { /* the full path: QR of X itself */
		dense_ws_free(&w);
		pmm_regress_result_free(res);
		res = pmm_regress_result_alloc_(in, &o, PMM_REGRESS_DENSE);
		if (!res || dense_ws_alloc(&w, in->n, in->p) != PMM_OK)
			return pmm_regress_nomem_(res, in, "fit", err);
		status = dense_core(&w, in, &o, res);
	}
	if (status == PMM_OK)
		status = pmm_regress_finish_(res, in->y, w.colss);
	dense_ws_free(&w);
	return pmm_regress_done_(res, status, "the dense QR", out, err);
}

int pmm_regress_dense_from_r_(const pmm_regress_input *in, const double *X, size_t ld,
			      const size_t *map, const double *r, const double *scale,
			      const double *colss, pmm_regress_result **out,
			      pmm_error *err)
{
	pmm_regress_opts_ o;
	int status = pmm_regress_begin_(in, out, &o, NULL, err);
	if (status != PMM_OK)
		return status;
	if (in->has_intercept) { /* as check_design: a nonzero constant */
		size_t c = map[in->intercept_col];
		double v0 = X[c];
		for (size_t i = 0; i < in->n; i++)
			if (X[i * ld + c] != v0 || v0 == 0.0)
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "regress: intercept column %zu is not a nonzero constant (row %zu)",
						     in->intercept_col, i);
	}
	if (surely_refined(r, in->p, fabs(r[in->p * (in->p + 1) + in->p]), o.flags))
		return PMM_OK; /* before allocating anything: the caller refits */
	dense_ws w;
	pmm_regress_result *res = pmm_regress_result_alloc_(in, &o, PMM_REGRESS_DENSE);
	if (!res || dense_ws_alloc(&w, in->p, in->p) != PMM_OK)
		return pmm_regress_nomem_(res, in, "fit", err);
	for (size_t j = 0; j < in->p; j++) {
		w.scale[j] = scale[map[j]];
		w.colss[j] = colss[map[j]];
	}
	int refine_it = 0;
	status = fast_from_triangle(&w, in, X, ld, map, r, &o, res, &refine_it);
	if (status == PMM_OK && !refine_it)
		status = pmm_regress_finish_(res, in->y, w.colss);
	dense_ws_free(&w);
	if (refine_it && status == PMM_OK) { /* the caller refits */
		pmm_regress_result_free(res);
		return PMM_OK;
	}
	return pmm_regress_done_(res, status, "the dense QR", out, err);
}
