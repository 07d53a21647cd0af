/* Design matrices of the test modes: rows of term values against forces, for
 * steady runs, for the harmonic components of dynamic runs, and for time
 * samples. One state builder (pmm_design_state) serves all three, so a term
 * means the same thing in every kind of row, and the same as in pmm synth
 * and pmm sim (the term algebra's state definition). */
#include <pmm/design.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

pmm_design *pmm_design_new(int eq, const pmm_term *terms, size_t p)
{
	if (p == 0 || !terms)
		return NULL;
	pmm_design *d = calloc(1, sizeof *d);
	if (!d)
		return NULL;
	d->eq = eq;
	d->p = p;
	d->term = malloc(p * sizeof *d->term);
	d->name = calloc(p, sizeof *d->name);
	if (!d->term || !d->name) {
		pmm_design_free(d);
		return NULL;
	}
	for (size_t j = 0; j < p; j++) {
		d->term[j] = terms[j];
		char buf[PMM_TERM_TEXT_MAX];
		pmm_term_string(&terms[j], buf, sizeof buf);
		d->name[j] = strdup(buf);
		if (!d->name[j]) {
			pmm_design_free(d);
			return NULL;
		}
	}
	return d;
}

void pmm_design_free(pmm_design *d)
{
	if (!d)
		return;
	if (d->name)
		for (size_t j = 0; j < d->p; j++)
			free(d->name[j]);
	free(d->name);
	free(d->term);
	free(d->X);
	free(d->y);
	free(d->row);
	free(d);
}

/* Room for one more row; returns its index or -1. */
static long new_row(pmm_design *d)
{
	if (d->n == d->cap) {
		size_t cap = d->cap ? 2 * d->cap : 64;
		double *X = realloc(d->X, cap * d->p * sizeof *X);
		if (!X)
			return -1;
		d->X = X;
		double *y = realloc(d->y, cap * sizeof *y);
		if (!y)
			return -1;
		d->y = y;
		pmm_row_info *ri = realloc(d->row, cap * sizeof *ri);
		if (!ri)
			return -1;
		d->row = ri;
		d->cap = cap;
	}
	return (long)d->n++;
}

static int add_row(pmm_design *d, const pmm_state *s, double y, pmm_row_info info)
{
	long i = new_row(d);
	if (i < 0)
		return PMM_ENOMEM;
	double *x = d->X + (size_t)i * d->p;
	for (size_t j = 0; j < d->p; j++)
		x[j] = pmm_term_value(&d->term[j], s);
	d->y[i] = y;
	d->row[i] = info;
	return PMM_OK;
}

int pmm_design_intercept(const pmm_design *d)
{
	for (size_t j = 0; j < d->p; j++) {
		if (pmm_term_degree(&d->term[j]) != 0 || d->n == 0 || d->X[j] == 0 ||
		    (d->named && strcmp(d->name[j], "0")))
			continue;
		size_t i = 1;
		while (i < d->n && d->X[i * d->p + j] == d->X[j])
			i++;
		if (i == d->n)
			return (int)j;
	}
	return -1;
}

int pmm_design_add_row(pmm_design *d, const double *x, double y, pmm_row_info info)
{
	long i = new_row(d);
	if (i < 0)
		return PMM_ENOMEM;
	memcpy(d->X + (size_t)i * d->p, x, d->p * sizeof *x);
	d->y[i] = y;
	d->row[i] = info;
	return PMM_OK;
}

void pmm_design_state(const pmm_run_result *r, double t, pmm_state *s)
{
	pmm_kinematics_state(&r->motion, t, r->U, r->lpp, r->delta, r->eta, s);
}

static const pmm_fourier *force_fit(const pmm_run_result *r, int eq)
{
	return eq == PMM_EQ_X ? &r->fx : eq == PMM_EQ_Y ? &r->fy : &r->fn_;
}

static double force_mean(const pmm_run_result *r, int eq)
{
	return eq == PMM_EQ_X ? r->X.mean : eq == PMM_EQ_Y ? r->Y.mean : r->N.mean;
}

/* One measured cycle sampled for quadrature: the state at each of the J
 * points and cos, sin of k theta there, computed once per run and shared by
 * all the terms of a design (the states cost trigonometry and the kinematics;
 * evaluating a term is cheap). */
struct cycle {
	int K;
	pmm_state s[PMM_DESIGN_QUADRATURE];
	double c[PMM_DESIGN_QUADRATURE][PMM_HARMONICS_MAX + 1];
	double sn[PMM_DESIGN_QUADRATURE][PMM_HARMONICS_MAX + 1];
};

static struct cycle *cycle_build(const pmm_run_result *r, int K)
{
	struct cycle *cy = malloc(sizeof *cy);
	if (!cy)
		return NULL;
	cy->K = K;
	const int J = PMM_DESIGN_QUADRATURE;
	const double w = r->omega, t0 = r->fy.t0;
	for (int j = 0; j < J; j++) {
		double th = 2 * M_PI * j / J;
		pmm_design_state(r, t0 + th / w, &cy->s[j]);
		for (int k = 1; k <= K; k++) {
			cy->c[j][k] = cos(k * th);
			cy->sn[j][k] = sin(k * th);
		}
	}
	return cy;
}

static void cycle_term(const struct cycle *cy, const pmm_term *t, double *mean, double *a, double *b)
{
	const int J = PMM_DESIGN_QUADRATURE, K = cy->K;
	double sum = 0;
	double ca[PMM_HARMONICS_MAX + 1] = {0}, sb[PMM_HARMONICS_MAX + 1] = {0};
	for (int j = 0; j < J; j++) {
		double v = pmm_term_value(t, &cy->s[j]);
		sum += v;
		for (int k = 1; k <= K; k++) {
			ca[k] += v * cy->c[j][k];
			sb[k] += v * cy->sn[j][k];
		}
	}
	*mean = sum / J;
	for (int k = 1; k <= K; k++) {
		a[k] = 2 * ca[k] / J;
		b[k] = 2 * sb[k] / J;
	}
}

int pmm_design_add_steady(pmm_design *d, const pmm_run_result *r, int run_index)
{
	pmm_state s;
	if (pmm_mode_is_dynamic(r->mode)) {
		/* the mean of each term over the cycle, not the term at the mean state */
		struct cycle *cy = cycle_build(r, 0);
		long i = cy ? new_row(d) : -1;
		if (i < 0) {
			free(cy);
			return PMM_ENOMEM;
		}
		for (size_t j = 0; j < d->p; j++)
			cycle_term(cy, &d->term[j], &d->X[(size_t)i * d->p + j], NULL, NULL);
		free(cy);
		d->y[i] = force_mean(r, d->eq);
		d->row[i] = (pmm_row_info){run_index, 'm', 0, 0, force_fit(r, d->eq)->se_c0};
		return PMM_OK;
	}
	pmm_design_state(r, 0.0, &s);
	const pmm_component *c = d->eq == PMM_EQ_X ? &r->X : d->eq == PMM_EQ_Y ? &r->Y : &r->N;
	return add_row(d, &s, force_mean(r, d->eq), (pmm_row_info){run_index, 'm', 0, 0, c->se_mean});
}

void pmm_design_term_harmonics(const pmm_run_result *r, const pmm_term *t, int K, double *mean,
			       double *a, double *b)
{
	struct cycle *cy = cycle_build(r, K);
	if (!cy) {
		*mean = NAN;
		for (int k = 1; k <= K; k++)
			a[k] = b[k] = NAN;
		return;
	}
	cycle_term(cy, t, mean, a, b);
	free(cy);
}

int pmm_design_terms_harmonics(const pmm_run_result *r, const pmm_term *t, size_t n, int K,
				double *out)
{
	if (!r || (!t && n) || !out || K < 0 || K > PMM_HARMONICS_MAX)
		return PMM_EINVAL;
	struct cycle *cy = cycle_build(r, K);
	if (!cy)
		return PMM_ENOMEM;
	const size_t w = (size_t)(2 * K + 1);
	for (size_t j = 0; j < n; j++) {
		double a[PMM_HARMONICS_MAX + 1], b[PMM_HARMONICS_MAX + 1];
		cycle_term(cy, &t[j], &out[j * w], a, b);
		for (int k = 1; k <= K; k++) {
			out[j * w + 2 * k - 1] = a[k];
			out[j * w + 2 * k] = b[k];
		}
	}
	free(cy);
	return PMM_OK;
}

int pmm_design_add_harmonic(pmm_design *d, const pmm_run_result *r, int run_index, int K,
			    int with_mean)
{
	const pmm_fourier *f = force_fit(r, d->eq);
	if (!pmm_mode_is_dynamic(r->mode) || K < 0 || K > f->K)
		return PMM_EINVAL;
	struct cycle *cy = cycle_build(r, K);
	if (!cy)
		return PMM_ENOMEM;
	size_t first = d->n, nrows = (size_t)(2 * K + (with_mean ? 1 : 0));
	for (size_t i = 0; i < nrows; i++)
		if (new_row(d) < 0) {
			d->n = first;
			free(cy);
			return PMM_ENOMEM;
		}
	double a[PMM_HARMONICS_MAX + 1], b[PMM_HARMONICS_MAX + 1], mean;
	for (size_t j = 0; j < d->p; j++) {
		cycle_term(cy, &d->term[j], &mean, a, b);
		size_t i = first;
		if (with_mean)
			d->X[i++ * d->p + j] = mean;
		for (int k = 1; k <= K; k++) {
			d->X[i++ * d->p + j] = a[k];
			d->X[i++ * d->p + j] = b[k];
		}
	}
	free(cy);
	size_t i = first;
	if (with_mean) {
		d->y[i] = f->c0;
		d->row[i++] = (pmm_row_info){run_index, 'm', 0, 0, f->se_c0};
	}
	for (int k = 1; k <= K; k++) {
		d->y[i] = f->a[k];
		d->row[i++] = (pmm_row_info){run_index, 'c', k, 0, f->se_a[k]};
		d->y[i] = f->b[k];
		d->row[i++] = (pmm_row_info){run_index, 's', k, 0, f->se_b[k]};
	}
	return PMM_OK;
}

int pmm_design_add_rebuilt(pmm_design *d, const pmm_run_result *r, int run_index, int K, int npp)
{
	const pmm_fourier *f = force_fit(r, d->eq);
	if (!pmm_mode_is_dynamic(r->mode) || K < 0 || K > f->K || npp < 1)
		return PMM_EINVAL;
	pmm_fourier g = *f;
	g.K = K;
	for (int j = 0; j < npp; j++) {
		double t = f->t0 + 2 * M_PI * j / (npp * r->omega);
		double y;
		pmm_harmonics_eval(&g, t, &y, NULL, NULL);
		pmm_state s;
		pmm_design_state(r, t, &s);
		int st = add_row(d, &s, y, (pmm_row_info){run_index, 't', 0, t, 0});
		if (st != PMM_OK)
			return st;
	}
	return PMM_OK;
}

struct sample_ctx {
	pmm_design *d;
	int run_index;
	int status;
};

static void on_sample(void *user, double t, const pmm_state *s, const double f[3])
{
	struct sample_ctx *c = user;
	if (c->status == PMM_OK)
		c->status = add_row(c->d, s, f[c->d->eq], (pmm_row_info){c->run_index, 't', 0, t, 0});
}

int pmm_design_add_samples(pmm_design *d, const pmm_campaign *c, const pmm_run *r, int run_index,
			   pmm_run_result *res, pmm_error *err)
{
	struct sample_ctx ctx = {d, run_index, PMM_OK};
	int st = pmm_analysis_run_samples(c, r, res, on_sample, &ctx, err);
	if (st == PMM_OK && ctx.status != PMM_OK)
		st = pmm_error_set(err, ctx.status, r->file, 0, 0, "out of memory building time rows");
	return st;
}
