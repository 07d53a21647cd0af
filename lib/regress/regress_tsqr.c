/* The triangle R of the QR of a tall design, computed over blocks of rows
 * (tall-skinny QR): each block, its columns scaled, is stacked under the R
 * of the rows before it and folded in by Householder reflections that act
 * on one row of R and the block's rows only. The block stays in cache and
 * neither Q nor a copy of the design is ever held, so the memory is
 * O(p^2) whatever n; the flops are those of a Householder QR, 2 n p^2.
 * The dense engine's fast path (regress_dense.c) and the row-block path
 * for compressed-column designs both feed it. Deterministic: a fixed block
 * size, a fixed order, no threads. */
#include "regress_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Rows per block: 128 rows of up to ~60 columns stay within L2. */
#define TSQR_BLOCK PMM_TSQR_BLOCK_

struct pmm_tsqr_ {
	size_t p1;       /* columns: p of X and y */
	size_t rows;     /* rows in the block so far */
	double *r;       /* p1 x p1 row-major, upper triangle */
	double *blk;     /* TSQR_BLOCK x p1 row-major */
	double *w;       /* p1 scratch */
};

pmm_tsqr_ *pmm_tsqr_alloc_(size_t p1)
{
	pmm_tsqr_ *t = calloc(1, sizeof *t);
	if (!t)
		return NULL;
	t->p1 = p1;
	t->r = calloc(p1 * p1, sizeof *t->r);
	t->blk = calloc(TSQR_BLOCK * p1, sizeof *t->blk);
	t->w = malloc(p1 * sizeof *t->w);
	if (!t->r || !t->blk || !t->w) {
		pmm_tsqr_free_(t);
		return NULL;
	}
	return t;
}

void pmm_tsqr_free_(pmm_tsqr_ *t)
{
	if (!t)
		return;
	free(t->r);
	free(t->blk);
	free(t->w);
	free(t);
}

/* x86-64 with GCC or Clang: an AVX2 clone beside the baseline one, picked
 * at load time. The loops are axpys (no reduction is vectorised, and
 * ISO C mode keeps a*b+c unfused), so both clones compute the same bits. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__SANITIZE_THREAD__)
#define PMM_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PMM_CLONES
#endif

/* Folds the block into R: for each column k the reflector that zeroes the
 * block's column k against R_kk (LAPACK's dlarfg convention, v_0 = 1),
 * applied to row k of R and the block's rows, as axpys along the rows. */
PMM_CLONES static void fold(pmm_tsqr_ *t)
{
	size_t p1 = t->p1, rows = t->rows;
	double *r = t->r, *b = t->blk, *w = t->w;
	for (size_t k = 0; k < p1; k++) {
		double sigma = 0.0;
		for (size_t i = 0; i < rows; i++)
			sigma += b[i * p1 + k] * b[i * p1 + k];
		if (sigma == 0.0)
			continue;
		double x0 = r[k * p1 + k], norm = sqrt(x0 * x0 + sigma);
		double beta = x0 > 0.0 ? -norm : norm;
		double tau = (beta - x0) / beta, inv = 1.0 / (x0 - beta);
		r[k * p1 + k] = beta;
		size_t nj = p1 - k - 1;
		if (nj == 0)
			continue;
		double *rk = r + k * p1 + k + 1;
		memcpy(w, rk, nj * sizeof *w);
		for (size_t i = 0; i < rows; i++) {
			double *bi = b + i * p1;
			double u = (bi[k] *= inv);
			const double *bj = bi + k + 1;
			for (size_t j = 0; j < nj; j++)
				w[j] += u * bj[j];
		}
		for (size_t j = 0; j < nj; j++) {
			w[j] *= tau;
			rk[j] -= w[j];
		}
		for (size_t i = 0; i < rows; i++) {
			double *bi = b + i * p1, u = bi[k];
			double *bj = bi + k + 1;
			for (size_t j = 0; j < nj; j++)
				bj[j] -= u * w[j];
		}
	}
	t->rows = 0;
}

double *pmm_tsqr_row_(pmm_tsqr_ *t)
{
	if (t->rows == TSQR_BLOCK)
		fold(t);
	double *row = t->blk + t->rows++ * t->p1;
	return row;
}

double *pmm_tsqr_rows_(pmm_tsqr_ *t, size_t k)
{
	if (t->rows + k > TSQR_BLOCK)
		fold(t);
	double *row = t->blk + t->rows * t->p1;
	memset(row, 0, k * t->p1 * sizeof *row);
	t->rows += k;
	return row;
}

const double *pmm_tsqr_finish_(pmm_tsqr_ *t)
{
	if (t->rows > 0)
		fold(t);
	return t->r;
}

void pmm_tsqr_dense_(pmm_tsqr_ *t, const double *X, const double *y, size_t n,
		     const double *inv_scale)
{
	size_t p = t->p1 - 1;
	for (size_t i = 0; i < n; i++) {
		double *row = pmm_tsqr_row_(t);
		const double *x = X + i * p;
		for (size_t j = 0; j < p; j++)
			row[j] = x[j] * inv_scale[j];
		row[p] = y[i];
	}
}
