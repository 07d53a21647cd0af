/* Ridge regression with the penalty chosen by generalised cross-validation
 * and truncated SVD, both from one SVD (GSL, one-sided Jacobi for accuracy
 * on the small, badly conditioned PMM designs) of the design with its
 * columns scaled to unit length. A fit is a set of filter factors f_i on
 * the singular directions: ridge f = s^2 / (s^2 + lambda), TSVD f = 1 for
 * the k largest and 0 beyond, OLS f = 1. Coefficients, effective degrees of
 * freedom, RSS (recomputed from the residuals, not from the filter
 * algebra), GCV and the estimator's covariance follow from them. */
#include <pmm/shrink.h>

#include <float.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void pmm_shrink_fit_free(pmm_shrink_fit *f)
{
	if (!f)
		return;
	free(f->coef);
	free(f->se);
	free(f->t);
	free(f->sv);
	free(f);
}

/* The SVD of the unit-column design: X D^-1 = U S V'. */
typedef struct svd {
	size_t n, p;
	double *d;        /* column norms */
	gsl_matrix *U;    /* n x p */
	gsl_matrix *V;    /* p x p */
	gsl_vector *S;    /* p */
	double *uty;      /* U'y */
	double yy, uu;    /* y'y, |U'y|^2 */
} svd;

static void svd_free(svd *z)
{
	free(z->d);
	gsl_matrix_free(z->U);
	gsl_matrix_free(z->V);
	gsl_vector_free(z->S);
	free(z->uty);
}

static int svd_make(const double *X, const double *y, size_t n, size_t p, svd *z)
{
	memset(z, 0, sizeof *z);
	z->n = n;
	z->p = p;
	if (!X || !y || p == 0)
		return PMM_EINVAL;
	if (n <= p)
		return PMM_EDATA;
	z->d = calloc(p, sizeof *z->d);
	z->U = gsl_matrix_alloc(n, p);
	z->V = gsl_matrix_alloc(p, p);
	z->S = gsl_vector_alloc(p);
	z->uty = calloc(p, sizeof *z->uty);
	if (!z->d || !z->U || !z->V || !z->S || !z->uty)
		return PMM_ENOMEM;
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(y[i]))
			return PMM_EDATA;
		z->yy += y[i] * y[i];
		for (size_t j = 0; j < p; j++) {
			if (!isfinite(X[i * p + j]))
				return PMM_EDATA;
			z->d[j] += X[i * p + j] * X[i * p + j];
		}
	}
	for (size_t j = 0; j < p; j++) {
		if (!(z->d[j] > 0))
			return PMM_EDATA;
		z->d[j] = sqrt(z->d[j]);
	}
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < p; j++)
			gsl_matrix_set(z->U, i, j, X[i * p + j] / z->d[j]);
	pmm_error_gsl_quiet();
	if (gsl_linalg_SV_decomp_jacobi(z->U, z->V, z->S) != GSL_SUCCESS)
		return PMM_EFAILED;
	for (size_t j = 0; j < p; j++) {
		double v = 0;
		for (size_t i = 0; i < n; i++)
			v += gsl_matrix_get(z->U, i, j) * y[i];
		z->uty[j] = v;
		z->uu += v * v;
	}
	return PMM_OK;
}

static double sv(const svd *z, size_t i)
{
	return gsl_vector_get(z->S, i);
}

/* Filter factors of a ridge penalty. */
static void ridge_filter(const svd *z, double lambda, double *f)
{
	for (size_t i = 0; i < z->p; i++) {
		double s2 = sv(z, i) * sv(z, i);
		f[i] = s2 > 0 ? s2 / (s2 + lambda) : 0.0;
	}
}

/* RSS from the filter algebra: |y|^2 - |U'y|^2 + sum ((1 - f) u'y)^2,
 * floored at 0 (rounding); for the GCV search only. */
static double gcv_of(const svd *z, const double *f)
{
	double rss = fmax(z->yy - z->uu, 0.0), df = 0;
	for (size_t i = 0; i < z->p; i++) {
		double r = (1 - f[i]) * z->uty[i];
		rss += r * r;
		df += f[i];
	}
	double dn = (double)z->n - df;
	return (double)z->n * rss / (dn * dn);
}

static double ridge_gcv(const svd *z, double lambda, double *f)
{
	ridge_filter(z, lambda, f);
	return gcv_of(z, f);
}

/* GCV-minimising lambda: a log grid, then golden section on log lambda
 * around the best grid point. */
static double choose_lambda(const svd *z, double *f)
{
	const int N = 121;
	double s0 = sv(z, 0) * sv(z, 0);
	double a = log(PMM_SHRINK_LAMBDA_MIN * s0), b = log(PMM_SHRINK_LAMBDA_MAX * s0);
	double h = (b - a) / (N - 1), best = INFINITY;
	int ib = 0;
	for (int i = 0; i < N; i++) {
		double g = ridge_gcv(z, exp(a + i * h), f);
		if (g < best) {
			best = g;
			ib = i;
		}
	}
	double lo = a + (ib > 0 ? ib - 1 : 0) * h, hi = a + (ib < N - 1 ? ib + 1 : N - 1) * h;
	const double r = 0.5 * (sqrt(5.0) - 1.0);
	double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
	double g1 = ridge_gcv(z, exp(x1), f), g2 = ridge_gcv(z, exp(x2), f);
	for (int it = 0; it < 60 && hi - lo > 1e-8; it++) {
		if (g1 < g2) {
			hi = x2;
			x2 = x1;
			g2 = g1;
			x1 = hi - r * (hi - lo);
			g1 = ridge_gcv(z, exp(x1), f);
		} else {
			lo = x1;
			x1 = x2;
			g1 = g2;
			x2 = lo + r * (hi - lo);
			g2 = ridge_gcv(z, exp(x2), f);
		}
	}
	double lam = exp(0.5 * (lo + hi));
	return ridge_gcv(z, lam, f) <= best ? lam : exp(a + ib * h);
}

/* The fit of filter factors f: coefficients, RSS from the residuals, df,
 * s, GCV, R, and the covariance s^2 D^-1 V diag(f^2 / s^2) V' D^-1. */
static int finish(const svd *z, const double *X, const double *y, const double *f, int method,
		  pmm_shrink_fit **out)
{
	size_t n = z->n, p = z->p;
	pmm_shrink_fit *F = calloc(1, sizeof *F);
	if (!F)
		return PMM_ENOMEM;
	F->coef = calloc(p, sizeof *F->coef);
	F->se = calloc(p, sizeof *F->se);
	F->t = calloc(p, sizeof *F->t);
	F->sv = calloc(p, sizeof *F->sv);
	if (!F->coef || !F->se || !F->t || !F->sv) {
		pmm_shrink_fit_free(F);
		return PMM_ENOMEM;
	}
	F->method = method;
	F->n = n;
	F->p = p;
	double w[256];
	for (size_t i = 0; i < p; i++) {
		F->sv[i] = sv(z, i);
		w[i] = F->sv[i] > 0 ? f[i] * z->uty[i] / F->sv[i] : 0.0;
		F->df += f[i];
	}
	for (size_t j = 0; j < p; j++) {
		double v = 0;
		for (size_t i = 0; i < p; i++)
			v += gsl_matrix_get(z->V, j, i) * w[i];
		F->coef[j] = v / z->d[j];
	}
	for (size_t i = 0; i < n; i++) {
		double r = y[i];
		for (size_t j = 0; j < p; j++)
			r -= X[i * p + j] * F->coef[j];
		F->rss += r * r;
	}
	double dfr = (double)n - F->df;
	F->s = sqrt(F->rss / dfr);
	F->gcv = (double)n * F->rss / (dfr * dfr);
	F->r = z->yy > 0 ? sqrt(fmax(1.0 - F->rss / z->yy, 0.0)) : NAN;
	F->cond = F->sv[p - 1] > 0 ? F->sv[0] / F->sv[p - 1] : INFINITY;
	for (size_t j = 0; j < p; j++) {
		double v = 0;
		for (size_t i = 0; i < p; i++)
			if (F->sv[i] > 0) {
				double q = gsl_matrix_get(z->V, j, i) * f[i] / F->sv[i];
				v += q * q;
			}
		F->se[j] = F->s * sqrt(v) / z->d[j];
		F->t[j] = F->coef[j] / F->se[j];
	}
	*out = F;
	return PMM_OK;
}

int pmm_shrink_ridge(const double *X, const double *y, size_t n, size_t p, double lambda,
		     pmm_shrink_fit **out)
{
	if (!out || p > 256)
		return PMM_EINVAL;
	*out = NULL;
	svd z;
	int st = svd_make(X, y, n, p, &z);
	double f[256];
	if (!st && lambda == 0 && !(sv(&z, p - 1) > 20.0 * (n + p) * DBL_EPSILON * sv(&z, 0)))
		st = PMM_ESINGULAR;
	if (!st) {
		double lam = lambda < 0 ? choose_lambda(&z, f) : lambda;
		ridge_filter(&z, lam, f);
		st = finish(&z, X, y, f, PMM_SHRINK_RIDGE, out);
		if (!st) {
			(*out)->lambda = lam;
			(*out)->k = lambda == 0 ? p : 0;
		}
	}
	svd_free(&z);
	return st;
}

int pmm_shrink_tsvd(const double *X, const double *y, size_t n, size_t p, size_t k,
		    pmm_shrink_fit **out)
{
	if (!out || p > 256)
		return PMM_EINVAL;
	*out = NULL;
	if (k > p)
		return PMM_ERANGE;
	svd z;
	int st = svd_make(X, y, n, p, &z);
	double f[256];
	if (!st) {
		size_t rank = 0;
		while (rank < p && sv(&z, rank) > 20.0 * (n + p) * DBL_EPSILON * sv(&z, 0))
			rank++;
		if (k > rank)
			st = PMM_ESINGULAR;
		size_t best = k;
		double gbest = INFINITY;
		for (size_t q = 1; !st && k == 0 && q <= rank; q++) {
			for (size_t i = 0; i < p; i++)
				f[i] = i < q ? 1.0 : 0.0;
			double g = gcv_of(&z, f);
			if (g < gbest) {
				gbest = g;
				best = q;
			}
		}
		for (size_t i = 0; i < p; i++)
			f[i] = i < best ? 1.0 : 0.0;
		if (!st)
			st = finish(&z, X, y, f, PMM_SHRINK_TSVD, out);
		if (!st)
			(*out)->k = best;
	}
	svd_free(&z);
	return st;
}
