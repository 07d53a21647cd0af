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

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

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
} search;

static double dot(const double *a, const double *b, size_t n)
{
	double s = 0.0;
	for (size_t i = 0; i < n; i++)
		s += a[i] * b[i];
	return s;
}

static void keep_model(search *s, size_t size, double score, uint64_t mask)
{
	kept *row = s->keep + size * s->K;
	size_t nk = s->nkeep[size];
	if (nk == s->K && !(score < row[nk - 1].score))
		return;
	size_t at = nk < s->K ? nk : s->K - 1;
	while (at > 0 && score < row[at - 1].score) {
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

/* The unit-scaled [X_forced X_free y] as an n x m GSL matrix. */
static gsl_matrix *scaled_columns(search *s)
{
	const pmm_design *d = s->c->d;
	size_t n = d->n, m = s->kb + s->nf + 1;
	gsl_matrix *a = gsl_matrix_alloc(n, m);
	if (!a)
		return NULL;
	for (size_t col = 0; col < m; col++) {
		size_t j = col < s->kb ? s->bcol[col] : col < m - 1 ? s->fcol[col - s->kb] : 0;
		double ss = 0.0;
		for (size_t i = 0; i < n; i++) {
			double v = col < m - 1 ? d->X[i * d->p + j] : d->y[i];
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

/* Column col of the working basis: the scaled data, or R of their QR when
 * that is shorter (RSS only: PRESS needs the rows). */
static int working_vectors(search *s, double *v)
{
	size_t n = s->c->n, m = s->kb + s->nf + 1;
	gsl_matrix *a = scaled_columns(s);
	if (!a)
		return PMM_ENOMEM;
	int compress = s->dim < n; /* as decided by alloc_search */
	if (compress) {
		gsl_vector *tau = gsl_vector_alloc(m);
		int ok = tau && gsl_linalg_QR_decomp(a, tau) == GSL_SUCCESS;
		gsl_vector_free(tau);
		if (!ok) {
			gsl_matrix_free(a);
			return tau ? PMM_EFAILED : PMM_ENOMEM;
		}
	}
	for (size_t col = 0; col < m; col++)
		for (size_t i = 0; i < s->dim; i++)
			v[col * s->dim + i] = compress && i > col ? 0.0 : gsl_matrix_get(a, i, col);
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
	pmm_select_criterion k = c->o.criterion;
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
	s->w = malloc((s->nf + 1) * s->stride * sizeof *s->w);
	s->h = s->press ? calloc((s->nf + 1) * n, sizeof *s->h) : NULL;
	s->q = malloc(dim * sizeof *s->q);
	s->keep = malloc((s->maxk + 1) * s->K * sizeof *s->keep);
	s->nkeep = calloc(s->maxk + 1, sizeof *s->nkeep);
	if (!s->w || (s->press && !s->h) || !s->q || !s->keep || !s->nkeep)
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
		if (s.kb > 0) {
			s.visited++;
			keep_model(&s, s.kb, score_of(&s, 0), 0);
		}
		enumerate(&s, 0, 0, 0, s.kb);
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
