/* The RSS workspace for term selection: stepwise and all-subsets search ask
 * for the residual sum of squares of thousands to millions of column
 * subsets of one design. Refitting each from the n x p data would cost
 * O(n k^2) per subset; instead the workspace compresses [X y] once into the
 * (p+1) x (p+1) triangle R of its QR (columns scaled to unit length), since
 * ||y - X_S b|| = ||r_y - R_S b|| for every subset S and every b. A subset
 * then costs a Cholesky of a (k+1) x (k+1) Gram block (fast) or a QR of a
 * (p+1) x (k+1) block (accurate); neither allocates. */
#include "regress_private.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A squared pivot of the fast method below this (of a unit-diagonal Gram
 * matrix: 1 - R^2 of the column on the earlier ones) is collinearity. */
#define FAST_PIVOT_TOL 1e-12

struct pmm_regress_ws {
	size_t n, p, m;       /* m = p + 1 columns of [X y] */
	double *r;            /* m x m row-major: R of scaled [X y] */
	double *gram;         /* m x m: R'R, the scaled Gram matrix */
	double *scale;        /* m column norms (1 for a zero column) */
	double *work;         /* m x m scratch */
	unsigned char *seen;  /* p flags, to refuse repeated indices */
	double yty, tss;
	double tol;           /* rank rule for the accurate method */
};

void pmm_regress_ws_free(pmm_regress_ws *ws)
{
	if (!ws)
		return;
	free(ws->r);
	free(ws->gram);
	free(ws->scale);
	free(ws->work);
	free(ws->seen);
	free(ws);
}

size_t pmm_regress_ws_n(const pmm_regress_ws *ws)
{
	return ws ? ws->n : 0;
}

size_t pmm_regress_ws_p(const pmm_regress_ws *ws)
{
	return ws ? ws->p : 0;
}

double pmm_regress_ws_tss(const pmm_regress_ws *ws, pmm_regress_convention c)
{
	if (!ws)
		return NAN;
	return c == PMM_REGRESS_CENTRED ? ws->tss : ws->yty;
}

/* Scaled [X y] as an n x m GSL matrix; the norms go to ws->scale. */
static gsl_matrix *scaled_xy(pmm_regress_ws *ws, const double *X, const double *y)
{
	size_t n = ws->n, p = ws->p, m = ws->m;
	gsl_matrix *a = gsl_matrix_alloc(n, m);
	if (!a)
		return NULL;
	for (size_t i = 0; i < n; i++) {
		for (size_t j = 0; j < p; j++)
			gsl_matrix_set(a, i, j, X[i * p + j]);
		gsl_matrix_set(a, i, p, y[i]);
	}
	for (size_t j = 0; j < m; j++) {
		gsl_vector_view c = gsl_matrix_column(a, j);
		double d = gsl_blas_dnrm2(&c.vector);
		ws->scale[j] = d > 0.0 ? d : 1.0;
		gsl_vector_scale(&c.vector, 1.0 / ws->scale[j]);
	}
	return a;
}

/* R of the QR of the scaled [X y]; with fewer rows than columns the data
 * themselves (zero-padded) already are an equivalent small problem. */
static int compress(pmm_regress_ws *ws, const double *X, const double *y)
{
	size_t n = ws->n, m = ws->m;
	gsl_matrix *a = scaled_xy(ws, X, y);
	if (!a)
		return PMM_ENOMEM;
	int status = PMM_OK;
	if (n >= m) {
		gsl_vector *tau = gsl_vector_alloc(m);
		if (!tau)
			status = PMM_ENOMEM;
		else if (gsl_linalg_QR_decomp(a, tau) != GSL_SUCCESS)
			status = PMM_EFAILED;
		gsl_vector_free(tau);
		for (size_t i = 0; status == PMM_OK && i < m; i++)
			for (size_t j = i; j < m; j++)
				ws->r[i * m + j] = gsl_matrix_get(a, i, j);
	} else {
		for (size_t i = 0; i < n; i++)
			for (size_t j = 0; j < m; j++)
				ws->r[i * m + j] = gsl_matrix_get(a, i, j);
	}
	gsl_matrix_free(a);
	for (size_t i = 0; i < m; i++) /* G = R'R */
		for (size_t j = i; j < m; j++) {
			double s = 0.0;
			for (size_t k = 0; k < m; k++)
				s += ws->r[k * m + i] * ws->r[k * m + j];
			ws->gram[i * m + j] = ws->gram[j * m + i] = s;
		}
	return status;
}

int pmm_regress_ws_new(const double *X, const double *y, size_t n, size_t p,
			 pmm_regress_ws **out)
{
	if (!out)
		return PMM_EINVAL;
	*out = NULL;
	if (!X || !y || p == 0)
		return PMM_EINVAL;
	if (n == 0)
		return PMM_EDATA;
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(y[i]))
			return PMM_EDATA;
		for (size_t j = 0; j < p; j++)
			if (!isfinite(X[i * p + j]))
				return PMM_EDATA;
	}
	pmm_error_gsl_quiet();
	pmm_regress_ws *ws = calloc(1, sizeof *ws);
	if (!ws)
		return PMM_ENOMEM;
	size_t m = p + 1;
	ws->n = n;
	ws->p = p;
	ws->m = m;
	ws->r = calloc(m * m, sizeof *ws->r);
	ws->gram = calloc(m * m, sizeof *ws->gram);
	ws->scale = calloc(m, sizeof *ws->scale);
	ws->work = calloc(m * m, sizeof *ws->work);
	ws->seen = calloc(p, 1);
	if (!ws->r || !ws->gram || !ws->scale || !ws->work || !ws->seen) {
		pmm_regress_ws_free(ws);
		return PMM_ENOMEM;
	}
	ws->yty = pmm_regress_uss_(y, n, 1);
	ws->tss = pmm_regress_css_(y, n, 1);
	ws->tol = pmm_regress_default_tol_(n, p);
	int status = compress(ws, X, y);
	if (status != PMM_OK) {
		pmm_regress_ws_free(ws);
		return status;
	}
	*out = ws;
	return PMM_OK;
}

/* In-place Cholesky of the (k+1) x (k+1) block of G on S and y. The last
 * squared pivot is the scaled RSS; it may round below zero for an exact
 * fit, which is RSS 0, not collinearity. */
static int rss_fast(pmm_regress_ws *ws, const size_t *cols, size_t k, double *rss)
{
	size_t m = ws->m, q = k + 1;
	double *a = ws->work;
	for (size_t i = 0; i < q; i++) {
		size_t gi = i < k ? cols[i] : ws->p;
		for (size_t j = 0; j <= i; j++) {
			size_t gj = j < k ? cols[j] : ws->p;
			a[i * q + j] = ws->gram[gi * m + gj];
		}
	}
	for (size_t j = 0; j < q; j++) {
		double d = a[j * q + j];
		for (size_t l = 0; l < j; l++)
			d -= a[j * q + l] * a[j * q + l];
		if (j == k) {
			*rss = (d > 0.0 ? d : 0.0) * ws->scale[ws->p] * ws->scale[ws->p];
			return PMM_OK;
		}
		if (d <= FAST_PIVOT_TOL)
			return PMM_ESINGULAR;
		d = sqrt(d);
		a[j * q + j] = d;
		for (size_t i = j + 1; i < q; i++) {
			double s = a[i * q + j];
			for (size_t l = 0; l < j; l++)
				s -= a[i * q + l] * a[j * q + l];
			a[i * q + j] = s / d;
		}
	}
	return PMM_OK; /* not reached: j == k returns */
}

/* Householder QR of [R_S r_y] (m x (k+1), column-major in the scratch);
 * the RSS is what is left of r_y below row k. */
static int rss_accurate(pmm_regress_ws *ws, const size_t *cols, size_t k,
			double *rss)
{
	size_t m = ws->m, q = k + 1;
	double *a = ws->work; /* column c at a + c * m */
	for (size_t c = 0; c < q; c++) {
		size_t g = c < k ? cols[c] : ws->p;
		for (size_t i = 0; i < m; i++)
			a[c * m + i] = ws->r[i * m + g];
	}
	for (size_t j = 0; j < k; j++) {
		double *v = a + j * m;
		double norm = 0.0;
		for (size_t i = j; i < m; i++)
			norm = hypot(norm, v[i]);
		if (norm <= ws->tol)
			return PMM_ESINGULAR;
		double alpha = v[j] > 0.0 ? -norm : norm;
		v[j] -= alpha; /* v = x - alpha e_j, H = I - 2 vv'/v'v */
		double vtv = 0.0;
		for (size_t i = j; i < m; i++)
			vtv += v[i] * v[i];
		for (size_t c = j + 1; c < q; c++) {
			double *u = a + c * m, s = 0.0;
			for (size_t i = j; i < m; i++)
				s += v[i] * u[i];
			s = 2.0 * s / vtv;
			for (size_t i = j; i < m; i++)
				u[i] -= s * v[i];
		}
		v[j] = alpha;
	}
	double s = 0.0;
	for (size_t i = k; i < m; i++)
		s += a[k * m + i] * a[k * m + i];
	*rss = s * ws->scale[ws->p] * ws->scale[ws->p];
	return PMM_OK;
}

int pmm_regress_ws_rss(pmm_regress_ws *ws, const size_t *cols, size_t k,
		       pmm_regress_rss_method method, double *rss)
{
	if (!ws || !rss || (k > 0 && !cols) || k > ws->p)
		return PMM_EINVAL;
	int ok = 1;
	size_t i = 0;
	for (; i < k && ok; i++) {
		ok = cols[i] < ws->p && !ws->seen[cols[i]];
		if (ok)
			ws->seen[cols[i]] = 1;
	}
	for (size_t j = 0; j < i; j++)
		if (cols[j] < ws->p)
			ws->seen[cols[j]] = 0;
	if (!ok)
		return PMM_EINVAL;
	if (k == 0) {
		*rss = ws->yty;
		return PMM_OK;
	}
	return method == PMM_RSS_ACCURATE ? rss_accurate(ws, cols, k, rss)
					  : rss_fast(ws, cols, k, rss);
}

const double *pmm_regress_ws_triangle_(const pmm_regress_ws *ws)
{
	return ws->r;
}

const double *pmm_regress_ws_scale_(const pmm_regress_ws *ws)
{
	return ws->scale;
}
