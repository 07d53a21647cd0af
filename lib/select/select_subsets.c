/* All-subsets term selection: the best models of each size by RSS (or by
 * PRESS when that is the criterion, since PRESS does not rank like RSS within
 * a size), then the chosen model across sizes by the criterion.
 *
 * The enumeration is depth first over the free candidates (neither forced
 * nor aliased), ordered by degree so that a term's hierarchy parents are
 * decided before it: a term is added only when its parents are in, so the
 * hierarchy rule prunes whole subtrees. Each node adds one column to its
 * parent's model by one step of modified Gram-Schmidt: the columns not yet
 * decided and y, already orthogonalised against the parent's columns, are
 * orthogonalised against the new one. For RSS the vectors live in the
 * compressed space of R of the QR of the unit-scaled [X y] (length p + 1,
 * independent of n); for PRESS they are the n-vectors, and the leverages
 * grow by the squares of the new orthonormal column. A node costs
 * O(dim * columns left), and most nodes of a depth-first enumeration have
 * few columns left, so 2^20 subsets take a fraction of a second. The kept
 * models are then refitted by the dense engine for their reported
 * statistics. */
#include "select_private.h"

#include "regress_private.h"

#include <gsl/gsl_matrix.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* A squared pivot (1 - R^2 of the new unit column on the model's columns)
 * at or below this is collinearity: the subset and all its supersets are
 * skipped. */
#define SUBSET_PIVOT_TOL 1e-13

typedef struct kept {
	double score;
	uint64_t mask;   /* free positions in */
} kept;

typedef struct search {
	pmm_select_ctx_ *c;
	size_t nf, kb;       /* free and forced columns */
	size_t *fcol;        /* free position -> design column */
	size_t *bcol;        /* forced -> design column */
	uint64_t *need;      /* free positions of each free column's parents */
	size_t dim, stride;  /* vector length; dim * (nf + 1) per level */
	double *w;           /* (nf + 1) levels of nf + 1 vectors (y last) */
	double *h;           /* PRESS: leverages, (nf + 1) levels of n */
	double *q;           /* dim: the new orthonormal vector */
	double yscale;       /* norm of y */
	int press;
	size_t maxk, K;
	kept *keep;          /* (maxk + 1) x K, ascending score per size */
	size_t *nkeep;       /* per size */
	size_t visited;
	/* branch and bound: one triangle of [X_S y] per depth */
	size_t L;            /* nf + 1, the stride of a triangle */
	double *tri;         /* (nf + 1) levels of L x L, row-major */
	size_t *pos;         /* (nf + 1) levels of nf free positions, R's order */
	double *crss;        /* nf: the children's RSS of a node */
	double *acc;         /* 2 (nf + 2): score_by_inverse's row and 1 / r_tt */
	size_t small;        /* sizes up to this were enumerated exhaustively */
} search;

static double dot(const double *a, const double *b, size_t n)
{
	double s = 0.0;
	for (size_t i = 0; i < n; i++)
		s += a[i] * b[i];
	return s;
}

/* Relative difference of two RSS at or below which they are a tie: the
 * same model reached by two paths (Gram-Schmidt or Givens) differs by a few
 * ulps, and a tie must not be decided by rounding. */
#define TIE_REL 1e-10

/* The order of two models of one size: by score, ties (within TIE_REL) to
 * the model whose highest differing design column is absent, i.e. the
 * smaller column mask, as a search of the masks in increasing order would
 * keep them. Every search ranks by this rule, so that they agree. */
static int ranks_before(const search *s, double a, uint64_t ma, double b, uint64_t mb)
{
	double tol = TIE_REL * fmax(fabs(a), fabs(b));
	if (a < b - tol)
		return 1;
	if (b < a - tol || ma == mb)
		return 0;
	uint64_t d = ma ^ mb;
	size_t top = 0;
	int found = 0;
	for (size_t i = 0; i < s->nf; i++)
		if ((d >> i & 1) && (!found || s->fcol[i] > s->fcol[top])) {
			top = i;
			found = 1;
		}
	return !(ma >> top & 1);
}

static void keep_model(search *s, size_t size, double score, uint64_t mask)
{
	kept *row = s->keep + size * s->K;
	size_t nk = s->nkeep[size];
	for (size_t i = 0; i < nk; i++)
		if (row[i].mask == mask)
			return; /* seeded by the greedy path, met again by the search */
	if (nk == s->K && !ranks_before(s, score, mask, row[nk - 1].score, row[nk - 1].mask))
		return;
	size_t at = nk < s->K ? nk : s->K - 1;
	while (at > 0 && ranks_before(s, score, mask, row[at - 1].score, row[at - 1].mask)) {
		row[at] = row[at - 1];
		at--;
	}
	row[at].score = score;
	row[at].mask = mask;
	if (nk < s->K)
		s->nkeep[size]++;
}

/* ---- setting up ---- */

static int by_degree(const pmm_design *d, size_t a, size_t b)
{
	int da = pmm_term_degree(&d->term[a]), db = pmm_term_degree(&d->term[b]);
	return da != db ? da < db : a < b;
}

/* Free columns in degree order (so parents come first), forced columns,
 * and each free column's parent mask. */
static int order_columns(search *s)
{
	pmm_select_ctx_ *c = s->c;
	for (size_t j = 0; j < c->p; j++) {
		if (!c->elig[j])
			continue;
		if (c->forced[j]) {
			s->bcol[s->kb++] = j;
			continue;
		}
		size_t at = s->nf++;
		while (at > 0 && by_degree(c->d, j, s->fcol[at - 1])) {
			s->fcol[at] = s->fcol[at - 1];
			at--;
		}
		s->fcol[at] = j;
	}
	if (s->nf > PMM_SELECT_SUBSETS_MAX_FREE)
		return pmm_error_set(c->err, PMM_ERANGE, NULL, 0, 0,
				     "select: %zu free candidates for all subsets (at most %d)",
				     s->nf, PMM_SELECT_SUBSETS_MAX_FREE);
	for (size_t i = 0; i < s->nf; i++) {
		size_t j = s->fcol[i];
		s->need[i] = 0;
		for (size_t a = 0; c->o.hierarchy && a < c->npar[j]; a++)
			for (size_t l = 0; l < i; l++)
				if (s->fcol[l] == c->par[j * PMM_F_COUNT + a])
					s->need[i] |= (uint64_t)1 << l;
	}
	return PMM_OK;
}

/* The design column behind column col of [X_forced X_free y] (m columns),
 * or SIZE_MAX for y. */
static size_t design_column(const search *s, size_t col, size_t m)
{
	return col < s->kb ? s->bcol[col] : col < m - 1 ? s->fcol[col - s->kb] : SIZE_MAX;
}

/* The unit-scaled [X_forced X_free y] as an n x m GSL matrix. */
static gsl_matrix *scaled_columns(search *s)
{
	const pmm_design *d = s->c->d;
	size_t n = d->n, m = s->kb + s->nf + 1;
	gsl_matrix *a = gsl_matrix_alloc(n, m);
	if (!a)
		return NULL;
	for (size_t col = 0; col < m; col++) {
		size_t j = design_column(s, col, m);
		double ss = 0.0;
		for (size_t i = 0; i < n; i++) {
			double v = j != SIZE_MAX ? d->X[i * d->p + j] : d->y[i];
			gsl_matrix_set(a, i, col, v);
			ss += v * v;
		}
		double scale = ss > 0.0 ? sqrt(ss) : 1.0;
		if (col == m - 1)
			s->yscale = scale;
		for (size_t i = 0; i < n; i++)
			gsl_matrix_set(a, i, col, gsl_matrix_get(a, i, col) / scale);
	}
	return a;
}

/* R of the QR of the unit-scaled [X_forced X_free y] (m columns), by the
 * regression engine's row blocks (pmm_tsqr_), into v (column col at v +
 * col * m, zero below the diagonal). */
static int compressed_vectors(search *s, double *v)
{
	const pmm_design *d = s->c->d;
	size_t n = d->n, p = d->p, m = s->kb + s->nf + 1;
	size_t *src = s->c->cols; /* p scratch: m - 1 <= p */
	double *invs = malloc(m * sizeof *invs);
	pmm_tsqr_ *t = pmm_tsqr_alloc_(m);
	if (!invs || !t) {
		free(invs);
		pmm_tsqr_free_(t);
		return PMM_ENOMEM;
	}
	for (size_t col = 0; col < m; col++) {
		size_t j = design_column(s, col, m);
		double ss = j == SIZE_MAX ? pmm_regress_uss_(d->y, n, 1) : pmm_regress_uss_(d->X + j, n, p);
		double scale = ss > 0.0 ? sqrt(ss) : 1.0;
		if (j == SIZE_MAX)
			s->yscale = scale;
		else
			src[col] = j;
		invs[col] = 1.0 / scale;
	}
	for (size_t i0 = 0; i0 < n; i0 += PMM_TSQR_BLOCK_) {
		size_t k = n - i0 < PMM_TSQR_BLOCK_ ? n - i0 : PMM_TSQR_BLOCK_;
		double *rows = pmm_tsqr_rows_(t, k);
		for (size_t i = 0; i < k; i++) {
			const double *x = d->X + (i0 + i) * p;
			double *row = rows + i * m;
			for (size_t col = 0; col + 1 < m; col++)
				row[col] = x[src[col]] * invs[col];
			row[m - 1] = d->y[i0 + i] * invs[m - 1];
		}
	}
	const double *r = pmm_tsqr_finish_(t);
	for (size_t col = 0; col < m; col++)
		for (size_t i = 0; i < m; i++)
			v[col * m + i] = i <= col ? r[i * m + col] : 0.0;
	pmm_tsqr_free_(t);
	free(invs);
	return PMM_OK;
}

/* Column col of the working basis: R of the QR of the scaled data when
 * that is shorter (RSS only: PRESS needs the rows), else the scaled data. */
static int working_vectors(search *s, double *v)
{
	size_t n = s->c->n, m = s->kb + s->nf + 1;
	if (s->dim < n) /* as decided by alloc_search: dim = m */
		return compressed_vectors(s, v);
	gsl_matrix *a = scaled_columns(s);
	if (!a)
		return PMM_ENOMEM;
	for (size_t col = 0; col < m; col++)
		for (size_t i = 0; i < s->dim; i++)
			v[col * s->dim + i] = gsl_matrix_get(a, i, col);
	gsl_matrix_free(a);
	return PMM_OK;
}

/* Orthogonalises the forced columns out of the free ones and y, giving the
 * vectors of level 0 (and the forced model's leverages). */
static int project_forced(search *s)
{
	size_t m = s->kb + s->nf + 1, dim = s->dim;
	double *v = malloc(m * dim * sizeof *v);
	if (!v)
		return PMM_ENOMEM;
	int status = working_vectors(s, v);
	for (size_t b = 0; status == PMM_OK && b < s->kb; b++) {
		double *x = v + b * dim, nrm2 = dot(x, x, dim);
		if (nrm2 <= SUBSET_PIVOT_TOL) {
			status = pmm_error_set(s->c->err, PMM_EDATA, NULL, 0, 0,
					       "select: the forced-in terms are collinear (%s)",
					       s->c->d->name[s->bcol[b]]);
			break;
		}
		double inv = 1.0 / sqrt(nrm2);
		for (size_t i = 0; i < dim; i++)
			x[i] *= inv;
		for (size_t i = 0; s->press && i < dim; i++)
			s->h[i] += x[i] * x[i];
		for (size_t col = b + 1; col < m; col++) {
			double *u = v + col * dim, a = dot(x, u, dim);
			for (size_t i = 0; i < dim; i++)
				u[i] -= a * x[i];
		}
	}
	if (status == PMM_OK)
		memcpy(s->w, v + s->kb * dim, (s->nf + 1) * dim * sizeof *v);
	free(v);
	return status;
}

/* ---- the enumeration ---- */

static double press_of(const search *s, const double *yres, const double *h)
{
	double sum = 0.0;
	for (size_t i = 0; i < s->dim; i++) {
		if (h[i] >= 1.0 - 1e-12)
			return INFINITY;
		double e = yres[i] * s->yscale / (1.0 - h[i]);
		sum += e * e;
	}
	return sum;
}

static double score_of(const search *s, size_t level)
{
	const double *yres = s->w + level * s->stride + s->nf * s->dim;
	if (s->press)
		return press_of(s, yres, s->h + level * s->dim);
	double r = dot(yres, yres, s->dim);
	return r * s->yscale * s->yscale;
}

/* Adds free column i to the model of this level, writing level + 1. */
static int add_column(search *s, size_t level, size_t i)
{
	size_t dim = s->dim;
	const double *w = s->w + level * s->stride;
	double *wn = s->w + (level + 1) * s->stride;
	const double *v = w + i * dim;
	double nrm2 = dot(v, v, dim);
	if (nrm2 <= SUBSET_PIVOT_TOL)
		return 0;
	double inv = 1.0 / sqrt(nrm2);
	for (size_t t = 0; t < dim; t++)
		s->q[t] = v[t] * inv;
	for (size_t col = i + 1; col <= s->nf; col++) {
		const double *u = w + col * dim;
		double *un = wn + col * dim, a = dot(s->q, u, dim);
		for (size_t t = 0; t < dim; t++)
			un[t] = u[t] - a * s->q[t];
	}
	if (s->press) {
		const double *h = s->h + level * dim;
		double *hn = s->h + (level + 1) * dim;
		for (size_t t = 0; t < dim; t++)
			hn[t] = h[t] + s->q[t] * s->q[t];
	}
	return 1;
}

static void enumerate(search *s, size_t level, size_t start, uint64_t mask, size_t size)
{
	if (size >= s->maxk)
		return;
	for (size_t i = start; i < s->nf; i++) {
		if ((mask & s->need[i]) != s->need[i] || !add_column(s, level, i))
			continue;
		uint64_t child = mask | (uint64_t)1 << i;
		s->visited++;
		keep_model(s, size + 1, score_of(s, level + 1), child);
		enumerate(s, level + 1, i + 1, child, size + 1);
	}
}

/* ---- branch and bound (RSS criteria) ----
 *
 * The search tree is Gatu and Kontoghiorghes' dropping-column tree over the
 * free candidates: a node is a model S, its columns in R's order, of which
 * the first k are fixed; its children drop one of the others, column j
 * (k <= j < |S|), and fix those before it. Every subset is one node. Any
 * model below a node is a subset of it, so its RSS is at least the node's
 * (the bound of Furnival and Wilson's leaps and bounds): a child whose RSS
 * already exceeds the worst kept model of every size its subtree can reach
 * is not entered. The children's RSS come from the inverse of the
 * trailing block of the node's triangle (score_children); a child that is
 * entered is R of its parent with one column deleted and
 * re-triangularised by Givens rotations, O(|S|^2). At every node the
 * droppable columns are first sorted by the RSS their removal costs, most
 * costly first, and the children are entered from the last: the strong
 * models fill the kept lists early, and the expensive subtrees (those that
 * lose a strong column) are then the ones cut. */

/* Margin of the bound: a subtree is cut only when its RSS exceeds the kept
 * one by more than rounding (relative PRUNE_REL plus an absolute floor on
 * the unit-scaled RSS), so that ties are still searched. */
#define PRUNE_REL 1e-9
#define PRUNE_ABS 1e-13

static double *tri_at(const search *s, size_t level)
{
	return s->tri + level * s->L * s->L;
}

/* R of the level-0 vectors [W_free y] by modified Gram-Schmidt, in the
 * free order: its pivots are those of the exhaustive search. */
static void root_triangle(search *s)
{
	size_t dim = s->dim, L = s->L;
	double *r = tri_at(s, 0), *v = s->w; /* level 0 is rewritten: not needed after */
	memset(r, 0, L * L * sizeof *r);
	for (size_t i = 0; i < L; i++) {
		double *q = v + i * dim, nrm = sqrt(dot(q, q, dim));
		r[i * L + i] = nrm;
		if (nrm == 0.0)
			continue;
		for (size_t t = 0; t < dim; t++)
			q[t] /= nrm;
		for (size_t j = i + 1; j < L; j++) {
			double *u = v + j * dim, a = dot(q, u, dim);
			r[i * L + j] = a;
			for (size_t t = 0; t < dim; t++)
				u[t] -= a * q[t];
		}
	}
	for (size_t i = 0; i < s->nf; i++)
		s->pos[i] = i;
}

/* Rotates rows i and i+1 of a (stride L) in columns c .. end-1 so that
 * a[i+1][c] becomes zero. The entries are those of unit-scaled columns,
 * far from overflow, so the plain square root serves (hypot is slow). */
static void givens(double *a, size_t L, size_t i, size_t c, size_t end)
{
	double x = a[i * L + c], y = a[(i + 1) * L + c];
	if (y == 0.0)
		return;
	double h = sqrt(x * x + y * y), cs = x / h, sn = y / h;
	a[i * L + c] = h;
	a[(i + 1) * L + c] = 0.0;
	for (size_t l = c + 1; l < end; l++) {
		double u = a[i * L + l], w = a[(i + 1) * L + l];
		a[i * L + l] = cs * u + sn * w;
		a[(i + 1) * L + l] = cs * w - sn * u;
	}
}

/* Rows j..m of dst = those of the triangle src (m columns and y) without
 * column j, re-triangularised: the part of the smaller model's triangle
 * that changes, O((m - j)^2). Returns its unit-scaled RSS; *ok is 0 when
 * one of the new pivots is collinear. */
static double drop_tail(const double *src, size_t L, size_t m, size_t j, double *dst,
			int *ok)
{
	for (size_t i = j; i <= m; i++) {
		double *row = dst + i * L;
		for (size_t c = i > j ? i : j + 1; c <= m; c++)
			row[c - 1] = src[i * L + c];
	}
	for (size_t i = j; i < m; i++)
		givens(dst, L, i, i, m);
	*ok = 1;
	for (size_t i = j; i + 1 < m; i++)
		if (dst[i * L + i] * dst[i * L + i] <= SUBSET_PIVOT_TOL)
			*ok = 0;
	double e = dst[(m - 1) * L + m - 1];
	return e * e;
}

/* Rows 0..j-1 of dst: those of src without column j (unchanged). */
static void drop_head(const double *src, size_t L, size_t m, size_t j, double *dst)
{
	for (size_t i = 0; i < j; i++) {
		const double *row = src + i * L;
		double *out = dst + i * L;
		for (size_t c = i; c < j; c++)
			out[c] = row[c];
		for (size_t c = j + 1; c <= m; c++)
			out[c - 1] = row[c];
	}
}

/* The number of leading pivots of a triangle of m columns that are not
 * collinear (m when none is). */
static size_t good_prefix(const double *r, size_t L, size_t m)
{
	size_t i = 0;
	while (i < m && r[i * L + i] * r[i * L + i] > SUBSET_PIVOT_TOL)
		i++;
	return i;
}

static int hierarchical(const search *s, uint64_t mask)
{
	for (size_t i = 0; i < s->nf; i++)
		if ((mask >> i & 1) && (mask & s->need[i]) != s->need[i])
			return 0;
	return 1;
}

static uint64_t mask_of(const size_t *pos, size_t m)
{
	uint64_t mask = 0;
	for (size_t c = 0; c < m; c++)
		mask |= (uint64_t)1 << pos[c];
	return mask;
}

/* Records a model of m free columns (mask) when it may be kept. */
static void consider(search *s, int ok, uint64_t mask, size_t m, double rss)
{
	size_t size = s->kb + m;
	if (size <= s->small)
		return; /* the small sizes are enumerated, not searched */
	s->visited++;
	if (size > s->maxk || !ok)
		return;
	if (s->c->o.hierarchy && !hierarchical(s, mask))
		return;
	keep_model(s, size, rss * s->yscale * s->yscale, mask);
}

/* 1 when some model below a node of m free columns (positions pos), k
 * fixed, with unit-scaled RSS rss, could still be kept: by the bound, and
 * under hierarchy only if the parents of the fixed columns are in the node
 * (every model below holds the fixed columns and no column outside). */
static int worth_entering(const search *s, const size_t *pos, size_t m, size_t k,
			  double rss)
{
	if (m == 0 || k >= m)
		return 0; /* nothing to drop */
	if (s->c->o.hierarchy) {
		uint64_t need = 0;
		for (size_t c = 0; c < k; c++)
			need |= s->need[pos[c]];
		if (need & ~mask_of(pos, m))
			return 0;
	}
	size_t lo = s->kb + k > s->small ? s->kb + k : s->small + 1, hi = s->kb + m - 1;
	if (hi > s->maxk)
		hi = s->maxk;
	double y2 = s->yscale * s->yscale, have = rss * y2;
	for (size_t size = lo; size <= hi; size++) {
		if (s->nkeep[size] < s->K)
			return 1;
		double bound = s->keep[size * s->K + s->K - 1].score;
		if (have <= bound + PRUNE_REL * bound + PRUNE_ABS * y2)
			return 1;
	}
	return 0;
}

/* Swaps columns c and c + 1 of a triangle of m columns and y (stride L)
 * and restores it by one Givens rotation of rows c, c + 1: O(m). */
static void swap_columns(double *r, size_t L, size_t m, size_t c)
{
	for (size_t i = 0; i <= c; i++) {
		double t = r[i * L + c];
		r[i * L + c] = r[i * L + c + 1];
		r[i * L + c + 1] = t;
	}
	r[(c + 1) * L + c] = r[(c + 1) * L + c + 1]; /* below the diagonal: not kept */
	r[(c + 1) * L + c + 1] = 0.0;
	givens(r, L, c, c, m + 1);
}

/* A bound on the relative rounding of the children's RSS from the inverse
 * of the trailing block (score_by_inverse), eps kappa_F (l + 1), above
 * which the node's children are scored by Givens instead: a hundredth of
 * the margin of the bound (PRUNE_REL), so that no subtree is cut by it. */
#define INVERSE_ERR 1e-11

/* The RSS of every child of the node (crss[j], j = k..m-1, unit-scaled) in
 * O(l^3 / 6) for the l = m - k droppable columns, without building the
 * children's triangles: the RSS of S without column j is RSS(S) + b_j^2 /
 * c_jj, b the coefficients (R b = r_y) and c_jj = [(R'R)^-1]_jj, and for
 * j >= k both come from the trailing l x l block of R alone: row j of its
 * inverse u_j (u_j R_22 = e_j') gives c_jj = |u_j|^2 and b_j = u_j r_y.
 * Givens rotations (drop_tail) cost O(l^3). Returns 0 (crss undefined)
 * when that is not accurate enough, by the condition number bound
 * kappa_F = |R_22|_F |R_22^-1|_F <= sqrt(l) |R_22^-1|_F (INVERSE_ERR; the
 * columns of R are unit columns rotated, so |R_22|_F^2 <= l), or when a child's new
 * pivots could be collinear: its pivot of column i is at least the
 * squared residual of column i on all the other columns of S, 1 / c_ii,
 * so max c_ii < 1 / (2 SUBSET_PIVOT_TOL) means no child is refused for
 * its new pivots. */
static int score_by_inverse(search *s, const double *r, size_t m, size_t k, double *crss)
{
	size_t L = s->L;
	double *acc = s->acc, *inv = s->acc + L + 1;
	double cn2 = 0.0, cmax = 0.0, e = r[m * L + m];
	for (size_t t = k; t < m; t++) {
		if (r[t * L + t] == 0.0)
			return 0;
		inv[t] = 1.0 / r[t * L + t];
	}
	for (size_t j = k; j < m; j++) {
		for (size_t q = j; q <= m; q++)
			acc[q] = 0.0;
		acc[j] = 1.0;
		double c = 0.0;
		for (size_t t = j; t < m; t++) { /* u_t, then subtract u_t R[t][.] */
			double u = acc[t] * inv[t];
			const double *row = r + t * L;
			c += u * u;
			for (size_t q = t + 1; q <= m; q++)
				acc[q] -= u * row[q];
		}
		double b = -acc[m]; /* -sum_t u_t r_y[t] */
		cn2 += c;
		if (c > cmax)
			cmax = c;
		crss[j] = e * e + b * b / c;
	}
	/* |R_22|_F^2 <= l: R's columns are those of unit columns, rotated */
	double l = (double)(m - k);
	return DBL_EPSILON * sqrt(l * cn2) * (l + 1.0) <= INVERSE_ERR &&
	       cmax < 0.5 / SUBSET_PIVOT_TOL;
}

/* Whether a model of this size and (approximate, unit-scaled) RSS could
 * enter the kept list, by the margin of the bound. */
static int may_keep(const search *s, size_t size, double rss)
{
	if (s->nkeep[size] < s->K)
		return 1;
	double y2 = s->yscale * s->yscale, worst = s->keep[size * s->K + s->K - 1].score;
	return rss * y2 <= worst + PRUNE_REL * worst + PRUNE_ABS * y2;
}

/* The RSS of every child of a node into crss[k..m-1], recording the
 * children that may be kept. By the inverse (score_by_inverse) where that
 * is accurate: a child that may be kept (may_keep) is then re-scored by
 * Givens, so that the kept lists hold the Givens RSS, as when every child
 * is scored so, and the inverse's RSS only decide what is cut, far inside
 * the bound's margin. */
static void score_children(search *s, size_t level, size_t m, size_t k)
{
	double *r = tri_at(s, level), *child = tri_at(s, level + 1);
	const size_t *pos = s->pos + level * s->nf;
	double *crss = s->crss + level * s->nf;
	size_t good = good_prefix(r, s->L, m);
	uint64_t mask = mask_of(pos, m);
	int ok;
	if (score_by_inverse(s, r, m, k, crss)) {
		size_t size = s->kb + m - 1;
		for (size_t j = k; j < m; j++) {
			if (size <= s->small)
				break; /* the small sizes are enumerated, not searched */
			s->visited++;
			uint64_t cmask = mask & ~((uint64_t)1 << pos[j]);
			if (size > s->maxk || good < j || !may_keep(s, size, crss[j]) ||
			    (s->c->o.hierarchy && !hierarchical(s, cmask)))
				continue;
			double rss = drop_tail(r, s->L, m, j, child, &ok);
			if (ok) /* always, by the bound on c_ii */
				keep_model(s, size, rss * s->yscale * s->yscale, cmask);
		}
		return;
	}
	for (size_t j = k; j < m; j++) {
		crss[j] = drop_tail(r, s->L, m, j, child, &ok);
		consider(s, ok && good >= j, mask & ~((uint64_t)1 << pos[j]), m - 1, crss[j]);
	}
}

/* Scores every child of the node (score_children) and sorts the droppable
 * columns by the RSS their removal leaves, largest first (ties to the
 * lower design column), by insertion: each step swaps two adjacent
 * columns of the triangle (swap_columns), so that a node whose order is
 * already nearly its parent's costs little; crss[k..m-1] then holds the
 * children's RSS in the new order. */
static void preorder(search *s, size_t level, size_t m, size_t k)
{
	double *r = tri_at(s, level);
	size_t *pos = s->pos + level * s->nf;
	double *crss = s->crss + level * s->nf;
	score_children(s, level, m, k);
	for (size_t j = k + 1; j < m; j++)
		for (size_t at = j; at > k; at--) {
			double a = crss[at - 1], b = crss[at];
			if (!(a < b || (a == b && s->fcol[pos[at - 1]] > s->fcol[pos[at]])))
				break;
			swap_columns(r, s->L, m, at - 1);
			crss[at - 1] = b;
			crss[at] = a;
			size_t t = pos[at - 1];
			pos[at - 1] = pos[at];
			pos[at] = t;
		}
}

static void branch(search *s, size_t level, size_t m, size_t k)
{
	double *r = tri_at(s, level), *child = tri_at(s, level + 1);
	size_t *pos = s->pos + level * s->nf, *cpos = s->pos + (level + 1) * s->nf;
	const double *crss = s->crss + level * s->nf;
	preorder(s, level, m, k);
	for (size_t j = m; j-- > k;) {
		for (size_t c = 0; c + 1 < m; c++)
			cpos[c] = pos[c < j ? c : c + 1];
		if (!worth_entering(s, cpos, m - 1, j, crss[j]))
			continue;
		int ok;
		drop_tail(r, s->L, m, j, child, &ok);
		drop_head(r, s->L, m, j, child);
		branch(s, level + 1, m - 1, j);
	}
}

/* Subsets of up to this many models are enumerated outright for the small
 * sizes: a small model's bound is weak (dropping a column from a large
 * correlated set costs little RSS), so the sizes 1, 2, 3 would keep most
 * subtrees of the search alive, while forward Gram-Schmidt over them is
 * cheap (at 30 candidates: 72 ms instead of 88). */
#define SMALL_BUDGET 8192
#define SMALL_SIZES 3 /* at most: 4 was slower at 20, 24 and 30 candidates */

/* Seeds the kept lists with a forward greedy path over the larger sizes
 * (each step adds the column that lowers the RSS most), on the level
 * vectors of enumerate's Gram-Schmidt: real models, so the bounds are tight
 * from the start of the tree search and most of its subtrees are cut when
 * first met. Uses levels 1..nf of s->w; level 0 is left as it is. */
static void greedy_seed(search *s)
{
	size_t dim = s->dim, nf = s->nf;
	double *w = s->w + s->stride, *y = w + nf * dim; /* level 1 as the work */
	memcpy(w, s->w, s->stride * sizeof *w);
	uint64_t mask = 0;
	for (size_t size = s->kb + 1; size <= s->maxk; size++) {
		long best = -1;
		double gain = 0.0;
		for (size_t i = 0; i < nf; i++) {
			if (mask >> i & 1 || (mask & s->need[i]) != s->need[i])
				continue;
			const double *v = w + i * dim;
			double nrm2 = dot(v, v, dim);
			if (nrm2 <= SUBSET_PIVOT_TOL)
				continue;
			double a = dot(v, y, dim), g = a * a / nrm2;
			if (best < 0 || g > gain) {
				best = (long)i;
				gain = g;
			}
		}
		if (best < 0)
			return;
		const double *v = w + (size_t)best * dim;
		double inv = 1.0 / sqrt(dot(v, v, dim));
		for (size_t t = 0; t < dim; t++)
			s->q[t] = v[t] * inv;
		mask |= (uint64_t)1 << best;
		for (size_t col = 0; col <= nf; col++) {
			if (col < nf && (mask >> col & 1))
				continue;
			double *u = w + col * dim, a = dot(s->q, u, dim);
			for (size_t t = 0; t < dim; t++)
				u[t] -= a * s->q[t];
		}
		if (size <= s->small)
			continue;
		s->visited++;
		keep_model(s, size, dot(y, y, dim) * s->yscale * s->yscale, mask);
	}
}

static void branch_and_bound(search *s)
{
	/* sizes up to kb + f first, f the most with sum_{i <= f} C(nf, i) within
	 * the budget, by the exhaustive enumeration (on level 0, which the
	 * triangle then overwrites) */
	double count = 1.0, binom = 1.0;
	size_t f = 0;
	while (f < s->nf && f < SMALL_SIZES) {
		binom = binom * (double)(s->nf - f) / (double)(f + 1);
		if (count + binom > SMALL_BUDGET)
			break;
		count += binom;
		f++;
	}
	size_t maxk = s->maxk;
	s->small = 0;
	if (f > 0) {
		s->maxk = s->kb + f < maxk ? s->kb + f : maxk;
		if (s->kb > 0) {
			s->visited++;
			keep_model(s, s->kb, score_of(s, 0), 0);
		}
		enumerate(s, 0, 0, 0, s->kb);
		s->small = s->maxk;
		s->maxk = maxk;
	}
	greedy_seed(s);
	root_triangle(s);
	size_t nf = s->nf;
	double e = tri_at(s, 0)[nf * s->L + nf];
	consider(s, good_prefix(tri_at(s, 0), s->L, nf) == nf, mask_of(s->pos, nf), nf, e * e);
	if (worth_entering(s, s->pos, nf, 0, e * e))
		branch(s, 0, nf, 0);
}

/* ---- the kept models, refitted ---- */

static const char *crit_name(pmm_select_criterion k)
{
	static const char *names[] = {"adj R^2", "AIC", "BIC", "Cp", "PRESS"};
	return names[k];
}

static double crit_value(const pmm_select_ctx_ *c, const pmm_regress_result *f, size_t k)
{
	switch (c->o.criterion) {
	case PMM_CRIT_ADJ_R2:
		return f->adj_r2;
	case PMM_CRIT_AIC:
		return f->aic;
	case PMM_CRIT_BIC:
		return f->bic;
	case PMM_CRIT_CP:
		return f->rss / (c->rss_full / (double)c->df_full) - (double)c->n +
		       2.0 * (double)k;
	default:
		return f->press;
	}
}

static int better(pmm_select_criterion k, double a, double b)
{
	return k == PMM_CRIT_ADJ_R2 ? a > b : a < b;
}

static int record_kept(search *s)
{
	pmm_select_ctx_ *c = s->c;
	pmm_select_result *r = c->res;
	unsigned char *in = c->tmp;
	const char *rank_by = s->press ? "PRESS" : "RSS";
	for (size_t size = 0; size <= s->maxk; size++)
		for (size_t rank = 0; rank < s->nkeep[size]; rank++) {
			const kept *e = &s->keep[size * s->K + rank];
			memset(in, 0, c->p);
			for (size_t b = 0; b < s->kb; b++)
				in[s->bcol[b]] = 1;
			for (size_t i = 0; i < s->nf; i++)
				if (e->mask >> i & 1)
					in[s->fcol[i]] = 1;
			int status = pmm_select_push_(c, in, -1, 0, NAN, NAN,
						      "size %zu, rank %zu by %s", size, rank + 1,
						      rank_by);
			if (status != PMM_OK)
				return status;
			pmm_select_step *st = &r->step[r->nstep - 1];
			if (c->rss_only) { /* the search alone: BIC from the search's RSS */
				double nn = (double)c->n;
				st->criterion = nn * log(e->score / nn) + (double)size * log(nn);
				size_t len = strlen(st->why);
				pmm_select_text_(st->why + len, sizeof st->why - len,
						 ": RSS = %.6g, BIC = %.6g", e->score, st->criterion);
				continue;
			}
			st->criterion = crit_value(c, st->fit, size);
			size_t len = strlen(st->why);
			pmm_select_text_(st->why + len, sizeof st->why - len, ": RSS = %.6g, %s = %.6g",
				 st->fit->rss, crit_name(c->o.criterion), st->criterion);
		}
	return PMM_OK;
}

static void choose(search *s)
{
	pmm_select_ctx_ *c = s->c;
	pmm_select_result *r = c->res;
	pmm_select_criterion k = c->rss_only ? PMM_CRIT_BIC : c->o.criterion;
	r->chosen = 0;
	for (size_t i = 1; i < r->nstep; i++)
		if (better(k, r->step[i].criterion, r->step[r->chosen].criterion))
			r->chosen = i;
	pmm_select_text_(r->why, sizeof r->why,
		 "%s = %.6g is the %s over the best %zu models of each size %zu..%zu "
		 "(%zu subsets searched)%s", crit_name(k), r->step[r->chosen].criterion,
		 k == PMM_CRIT_ADJ_R2 ? "largest" : "smallest", s->K,
		 r->step[0].k, r->step[r->nstep - 1].k, s->visited, c->start_note);
}

static void free_search(search *s)
{
	free(s->fcol);
	free(s->bcol);
	free(s->need);
	free(s->w);
	free(s->h);
	free(s->q);
	free(s->keep);
	free(s->nkeep);
	free(s->tri);
	free(s->pos);
	free(s->crss);
	free(s->acc);
}

static int alloc_search(search *s)
{
	pmm_select_ctx_ *c = s->c;
	size_t p = c->p;
	s->fcol = calloc(p, sizeof *s->fcol);
	s->bcol = calloc(p, sizeof *s->bcol);
	s->need = calloc(p, sizeof *s->need);
	if (!s->fcol || !s->bcol || !s->need)
		return PMM_ENOMEM;
	int status = order_columns(s);
	if (status != PMM_OK)
		return status;
	size_t m = s->kb + s->nf + 1, n = c->n;
	s->press = c->o.criterion == PMM_CRIT_PRESS;
	size_t dim = !s->press && n > m ? m : n;
	s->dim = dim;
	s->stride = dim * (s->nf + 1);
	s->K = c->o.best_per_size;
	s->maxk = s->kb + s->nf;
	if (s->maxk > n - 1)
		s->maxk = n - 1;
	if (c->o.max_size > 0 && s->maxk > c->o.max_size)
		s->maxk = c->o.max_size > s->kb ? c->o.max_size : s->kb;
	/* the levels of s->w: every depth for the enumerations; for the branch
	 * and bound those of the small sizes, and at least two (greedy_seed) */
	size_t levels = s->press || c->exhaustive ? s->nf + 1
			: (s->nf < SMALL_SIZES ? s->nf : SMALL_SIZES) + 1;
	if (levels < 2)
		levels = 2;
	s->w = malloc(levels * s->stride * sizeof *s->w);
	s->h = s->press ? calloc((s->nf + 1) * n, sizeof *s->h) : NULL;
	s->q = malloc(dim * sizeof *s->q);
	s->keep = malloc((s->maxk + 1) * s->K * sizeof *s->keep);
	s->nkeep = calloc(s->maxk + 1, sizeof *s->nkeep);
	if (!s->w || (s->press && !s->h) || !s->q || !s->keep || !s->nkeep)
		return PMM_ENOMEM;
	if (s->press || c->exhaustive)
		return PMM_OK;
	size_t L = s->L = s->nf + 1;
	s->tri = malloc((s->nf + 1) * L * L * sizeof *s->tri);
	s->pos = malloc((s->nf + 1) * (s->nf + 1) * sizeof *s->pos);
	s->crss = malloc((s->nf + 1) * L * sizeof *s->crss);
	s->acc = malloc(2 * (L + 1) * sizeof *s->acc);
	if (!s->tri || !s->pos || !s->crss || !s->acc)
		return PMM_ENOMEM;
	return PMM_OK;
}

int pmm_select_subsets_(pmm_select_ctx_ *c)
{
	search s = {0};
	s.c = c;
	int status = alloc_search(&s);
	if (status == PMM_OK)
		status = project_forced(&s);
	if (status == PMM_OK) {
		if (!s.press && !c->exhaustive) {
			branch_and_bound(&s);
		} else {
			if (s.kb > 0) {
				s.visited++;
				keep_model(&s, s.kb, score_of(&s, 0), 0);
			}
			enumerate(&s, 0, 0, 0, s.kb);
		}
		c->res->n_evaluated = s.visited;
		status = record_kept(&s);
	}
	if (status == PMM_OK && c->res->nstep == 0)
		status = pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
				       "select: no subset of the candidates could be fitted");
	if (status == PMM_OK)
		choose(&s);
	free_search(&s);
	return status;
}
