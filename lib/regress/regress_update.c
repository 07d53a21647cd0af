/* The QR of a column subset, updated one column at a time: what stepwise
 * and backward selection need when each model differs from the last by one
 * term. The object starts from a compressed triangle R of the column-scaled
 * [X y] ((p+1) x (p+1): the RSS workspace's, regress_ws.c, or the row
 * blocks', regress_tsqr.c) and holds
 * G = Q_S' R, every candidate column and y rotated by the orthogonal
 * transformations so far. The columns of the current model S, kept in
 * increasing index order (the order a from-scratch fit of S uses), form an
 * upper triangle in the first k rows of G; y's column holds Q'y, and its
 * rows k.. the residual. Adding a column inserts it at its place and
 * restores the triangle by Givens rotations from the bottom (the "spike" of
 * Golub and Van Loan's qrinsert, 6.5.2); dropping one removes it and
 * restores the triangle by Givens rotations below the diagonal (qrdelete).
 * Each update costs O(p^2) flops however many rows the design has, and is
 * backward stable like the rotations it is made of. */
#include "regress_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct pmm_qrup_ {
	size_t p, m;          /* candidates, m = p + 1 columns of G */
	const double *r0;     /* m x m: the workspace's R (borrowed) */
	double yscale;        /* norm of y behind r0's last column */
	double *g;            /* m x m row-major: Q_S' R */
	size_t *ord;          /* k columns of S, increasing */
	unsigned char *in;    /* p flags: in S */
	size_t k;
	size_t updates;       /* adds and drops since the last reset */
};

void pmm_qrup_free_(pmm_qrup_ *u)
{
	if (!u)
		return;
	free(u->g);
	free(u->ord);
	free(u->in);
	free(u);
}

void pmm_qrup_reset_(pmm_qrup_ *u)
{
	memcpy(u->g, u->r0, u->m * u->m * sizeof *u->g);
	memset(u->in, 0, u->p);
	u->k = 0;
	u->updates = 0;
}

int pmm_qrup_alloc_(const double *r, size_t p, double yscale, pmm_qrup_ **out)
{
	*out = NULL;
	pmm_qrup_ *u = calloc(1, sizeof *u);
	if (!u)
		return PMM_ENOMEM;
	u->p = p;
	u->m = p + 1;
	u->r0 = r;
	u->yscale = yscale;
	u->g = malloc(u->m * u->m * sizeof *u->g);
	u->ord = malloc(u->p * sizeof *u->ord);
	u->in = calloc(u->p, 1);
	if (!u->g || !u->ord || !u->in) {
		pmm_qrup_free_(u);
		return PMM_ENOMEM;
	}
	pmm_qrup_reset_(u);
	*out = u;
	return PMM_OK;
}

/* Rotates rows a and b of G so that G[b][col] becomes 0. */
static void rotate(pmm_qrup_ *u, size_t a, size_t b, size_t col)
{
	size_t m = u->m;
	double *ra = u->g + a * m, *rb = u->g + b * m;
	double x = ra[col], z = rb[col];
	if (z == 0.0)
		return;
	double h = hypot(x, z), c = x / h, s = z / h;
	for (size_t j = 0; j < m; j++) {
		double t = c * ra[j] + s * rb[j];
		rb[j] = c * rb[j] - s * ra[j];
		ra[j] = t;
	}
	rb[col] = 0.0;
}

int pmm_qrup_add_(pmm_qrup_ *u, size_t j)
{
	if (j >= u->p || u->in[j] || u->k >= u->m - 1)
		return PMM_EINVAL;
	size_t pos = 0;
	while (pos < u->k && u->ord[pos] < j)
		pos++;
	/* zero column j from the bottom up to row pos: below row k this
	 * touches only the residual rows; from row k up, each rotation of
	 * rows (i-1, i) gives the column then at position i its diagonal */
	for (size_t i = u->m - 1; i > pos; i--)
		rotate(u, i - 1, i, j);
	memmove(u->ord + pos + 1, u->ord + pos, (u->k - pos) * sizeof *u->ord);
	u->ord[pos] = j;
	u->in[j] = 1;
	u->k++;
	u->updates++;
	return PMM_OK;
}

int pmm_qrup_drop_(pmm_qrup_ *u, size_t j)
{
	if (j >= u->p || !u->in[j])
		return PMM_EINVAL;
	size_t pos = 0;
	while (u->ord[pos] != j)
		pos++;
	memmove(u->ord + pos, u->ord + pos + 1, (u->k - pos - 1) * sizeof *u->ord);
	u->in[j] = 0;
	u->k--;
	/* the columns after pos sit one row too low: rotate each back */
	for (size_t i = pos; i < u->k; i++)
		rotate(u, i, i + 1, u->ord[i]);
	u->updates++;
	return PMM_OK;
}

int pmm_qrup_move_to_(pmm_qrup_ *u, const unsigned char *in)
{
	size_t drops = 0, adds = 0, want = 0;
	for (size_t j = 0; j < u->p; j++) {
		want += in[j] != 0;
		drops += u->in[j] && !in[j];
		adds += !u->in[j] && in[j];
	}
	/* a long way from here: start again from the empty model (and so
	 * from the workspace's R, which also bounds the rounding that the
	 * updates accumulate) */
	if (drops + adds > want || u->updates + drops + adds > 4 * u->m) {
		pmm_qrup_reset_(u);
		drops = 0;
	}
	for (size_t j = 0; drops > 0 && j < u->p; j++)
		if (u->in[j] && !in[j]) {
			pmm_qrup_drop_(u, j);
			drops--;
		}
	for (size_t j = 0; j < u->p; j++)
		if (!u->in[j] && in[j]) {
			int status = pmm_qrup_add_(u, j);
			if (status != PMM_OK)
				return status;
		}
	return PMM_OK;
}

size_t pmm_qrup_k_(const pmm_qrup_ *u)
{
	return u->k;
}

const size_t *pmm_qrup_cols_(const pmm_qrup_ *u)
{
	return u->ord;
}

double pmm_qrup_rss_(const pmm_qrup_ *u)
{
	size_t m = u->m;
	double s = 0.0;
	for (size_t i = u->k; i < m; i++)
		s += u->g[i * m + u->p] * u->g[i * m + u->p];
	return s * u->yscale * u->yscale;
}

void pmm_qrup_triangle_(const pmm_qrup_ *u, double *r)
{
	size_t m = u->m, k = u->k, q = k + 1;
	memset(r, 0, q * q * sizeof *r);
	for (size_t a = 0; a < k; a++) {
		const double *ga = u->g + a * m;
		for (size_t b = a; b < k; b++)
			r[a * q + b] = ga[u->ord[b]];
		r[a * q + k] = ga[u->p] * u->yscale;
	}
	r[k * q + k] = sqrt(pmm_qrup_rss_(u));
}

/* The RSS of the model with column j added, from the rows k.. of G alone:
 * the reflection that takes column j there to a multiple of e_k takes y's
 * rows k.. to its new residual. NaN when what is left of column j there
 * has norm <= tol (collinear with the model). O(p - k). */
double pmm_qrup_rss_added_(const pmm_qrup_ *u, size_t j, double tol)
{
	size_t m = u->m, k = u->k;
	const double *g = u->g;
	double nx = 0.0;
	for (size_t i = k; i < m; i++)
		nx = hypot(nx, g[i * m + j]);
	if (!(nx > tol))
		return NAN;
	/* v = x - alpha e_k, alpha = -sign(x_k) ||x||; (H y)_k = y_k - 2 v_k (v'y)/(v'v) */
	double xk = g[k * m + j], alpha = xk > 0.0 ? -nx : nx;
	double vk = xk - alpha, vtv = vk * vk, vty = vk * g[k * m + u->p];
	for (size_t i = k + 1; i < m; i++) {
		vtv += g[i * m + j] * g[i * m + j];
		vty += g[i * m + j] * g[i * m + u->p];
	}
	double s = 2.0 * vty / vtv, rss = 0.0;
	for (size_t i = k + 1; i < m; i++) { /* rows k+1.. of H y */
		double e = g[i * m + u->p] - s * g[i * m + j];
		rss += e * e;
	}
	return rss * u->yscale * u->yscale;
}

/* The RSS of the model with column j dropped: the rotations of a drop
 * applied to a copy of the part of the triangle they touch (rows and
 * columns after j's position, and y), whose last row then holds what the
 * residual gains. work holds (p+1)^2 values. O((k - pos)^2). */
double pmm_qrup_rss_dropped_(const pmm_qrup_ *u, size_t j, double *work)
{
	size_t m = u->m, k = u->k, pos = 0;
	while (pos < k && u->ord[pos] != j)
		pos++;
	if (pos == k)
		return NAN;
	size_t q = k - pos, w = q; /* rows pos..k-1; columns: the q - 1 after j, then y */
	for (size_t a = 0; a < q; a++) {
		const double *ga = u->g + (pos + a) * m;
		for (size_t b = 0; b + 1 < q; b++)
			work[a * w + b] = ga[u->ord[pos + 1 + b]];
		work[a * w + q - 1] = ga[u->p];
	}
	for (size_t i = 0; i + 1 < q; i++) {
		double *ra = work + i * w, *rb = work + (i + 1) * w;
		double x = ra[i], z = rb[i];
		if (z == 0.0)
			continue;
		double h = hypot(x, z), c = x / h, s = z / h;
		for (size_t b = i; b < w; b++) {
			double t = c * ra[b] + s * rb[b];
			rb[b] = c * rb[b] - s * ra[b];
			ra[b] = t;
		}
	}
	double e = work[(q - 1) * w + q - 1] * u->yscale;
	return pmm_qrup_rss_(u) + e * e;
}

const unsigned char *pmm_qrup_in_(const pmm_qrup_ *u)
{
	return u->in;
}
