/* Fast evaluation of a model condition: compile once, evaluate many times.
 *
 * Compiling turns the terms of X, Y and N into one table of distinct
 * monomials, ordered so that each is an earlier one times one factor
 * (vrr = vr * r, vr = v * r, v = 1 * v), and a list of the monomials that
 * some equation uses, each with its three coefficients (X, Y, N; zero where
 * an equation lacks the term). An evaluation is then one multiply per
 * monomial and three multiply-adds per used monomial, with no parsing, no
 * pow() and no branches on term shape. Y and N, which share most terms,
 * read each monomial once; terms whose coefficients are all zero (the
 * assumed X'vv = 0) cost nothing. The sums run in two interleaved sets of
 * accumulators to shorten the floating-point add latency chain. The overlay
 * merge (the astern X block replacing its terms of the ahead condition)
 * happens here, at compile time. */
#include <pmm/model.h>

#include <stdlib.h>
#include <string.h>

#define MAX_MONO 1024
#define MAX_ACC 256

typedef struct acc_term {
	int eq, acc;           /* equation, acceleration 0 u. 1 v. 2 r. */
	unsigned short rest;   /* monomial of the term without the acceleration */
	double coef;
} acc_term;

struct pmm_model_compiled {
	size_t nmono;
	unsigned short par[MAX_MONO]; /* mono[k] = mono[par[k]] * x[fac[k]] */
	unsigned char fac[MAX_MONO];
	size_t nused;                 /* even: padded with a zero entry */
	unsigned short uidx[MAX_MONO];
	double ucoef[MAX_MONO][PMM_EQ_COUNT];
	size_t nacc;
	acc_term acc[MAX_ACC];
	int nonlinear_acc;
	double mass[PMM_MASS_COUNT];
};

/* Compile-time scratch: the monomials and their summed coefficients. */
typedef struct scratch {
	pmm_term mono[MAX_MONO];
	double coef[MAX_MONO][PMM_EQ_COUNT];
} scratch;

/* Index of monomial t, adding it (and its chain of parents) if new; -1 when
 * the table is full. */
static long mono_index(pmm_model_compiled *c, scratch *w, const pmm_term *t)
{
	for (size_t k = 0; k < c->nmono; k++)
		if (pmm_term_equal(&w->mono[k], t))
			return (long)k;
	int last = PMM_F_COUNT - 1;
	while (last >= 0 && t->e[last] == 0)
		last--;
	pmm_term parent = *t;
	parent.e[last]--; /* t is not the constant: that is mono[0] */
	long p = mono_index(c, w, &parent);
	if (p < 0 || c->nmono == MAX_MONO)
		return -1;
	w->mono[c->nmono] = *t;
	c->par[c->nmono] = (unsigned short)p;
	c->fac[c->nmono] = (unsigned char)last;
	return (long)c->nmono++;
}

/* Records a term's share of the added-mass matrix a[eq][acc]. */
static int add_accel(pmm_model_compiled *c, scratch *w, int eq,
		     const pmm_term *t, double coef)
{
	static const int acc_factor[3] = { PMM_F_UD, PMM_F_VD, PMM_F_RD };
	int degree = pmm_term_accel_degree(t);
	if (degree == 0)
		return PMM_OK;
	if (degree > 1) {
		c->nonlinear_acc = 1;
		return PMM_OK;
	}
	int j = 0;
	while (t->e[acc_factor[j]] == 0)
		j++;
	pmm_term rest = *t;
	rest.e[acc_factor[j]] = 0;
	long k = mono_index(c, w, &rest);
	if (k < 0 || c->nacc == MAX_ACC)
		return PMM_ERANGE;
	acc_term *a = &c->acc[c->nacc++];
	a->eq = eq;
	a->acc = j;
	a->rest = (unsigned short)k;
	a->coef = coef;
	return PMM_OK;
}

static int add_term(pmm_model_compiled *c, scratch *w, int eq,
		    const pmm_term *t, double v)
{
	long k = mono_index(c, w, t);
	if (k < 0)
		return PMM_ERANGE;
	w->coef[k][eq] += v;
	return add_accel(c, w, eq, t, v);
}

/* The value the compiled model uses for a base coefficient: the overlay's
 * when the overlay has the same term. */
static double merged_value(const pmm_condition *ov, int eq, const pmm_coef *cf)
{
	for (size_t k = 0; ov && k < ov->ncoef[eq]; k++)
		if (pmm_term_equal(&ov->coef[eq][k].term, &cf->term))
			return ov->coef[eq][k].value;
	return cf->value;
}

static int in_condition(const pmm_condition *c, int eq, const pmm_term *t)
{
	for (size_t k = 0; k < c->ncoef[eq]; k++)
		if (pmm_term_equal(&c->coef[eq][k].term, t))
			return 1;
	return 0;
}

static int compile_equation(pmm_model_compiled *c, scratch *w, int eq,
			    const pmm_condition *base, const pmm_condition *ov)
{
	int st = PMM_OK;
	for (size_t k = 0; !st && k < base->ncoef[eq]; k++) {
		const pmm_coef *cf = &base->coef[eq][k];
		st = add_term(c, w, eq, &cf->term, merged_value(ov, eq, cf));
	}
	for (size_t k = 0; !st && ov && k < ov->ncoef[eq]; k++) {
		const pmm_coef *cf = &ov->coef[eq][k];
		if (!in_condition(base, eq, &cf->term))
			st = add_term(c, w, eq, &cf->term, cf->value);
	}
	return st;
}

/* The used-monomial list: every monomial with a non-zero coefficient in
 * some equation, in table order, padded to an even length. */
static void build_used(pmm_model_compiled *c, const scratch *w)
{
	for (size_t k = 0; k < c->nmono; k++) {
		const double *cf = w->coef[k];
		if (cf[0] == 0.0 && cf[1] == 0.0 && cf[2] == 0.0)
			continue;
		c->uidx[c->nused] = (unsigned short)k;
		memcpy(c->ucoef[c->nused], cf, sizeof c->ucoef[0]);
		c->nused++;
	}
	if (c->nused % 2) { /* 0 * mono[0] = 0; odd nused < MAX_MONO (even) */
		c->uidx[c->nused] = 0;
		memset(c->ucoef[c->nused], 0, sizeof c->ucoef[0]);
		c->nused++;
	}
}

int pmm_model_compile(const pmm_model *m, size_t base, size_t overlay,
		      pmm_model_compiled **out)
{
	if (!out)
		return PMM_EINVAL;
	*out = NULL;
	const pmm_condition *b = pmm_model_condition(m, base);
	const pmm_condition *ov = overlay == PMM_MODEL_NO_OVERLAY
					  ? NULL : pmm_model_condition(m, overlay);
	if (!b || (overlay != PMM_MODEL_NO_OVERLAY && !ov))
		return PMM_EINVAL;
	pmm_model_compiled *c = calloc(1, sizeof *c);
	scratch *w = calloc(1, sizeof *w);
	if (!c || !w) {
		free(c);
		free(w);
		return PMM_ENOMEM;
	}
	c->nmono = 1; /* mono[0] is the constant 1 */
	int st = PMM_OK;
	for (int eq = 0; !st && eq < PMM_EQ_COUNT; eq++)
		st = compile_equation(c, w, eq, b, ov);
	if (!st)
		build_used(c, w);
	free(w);
	if (st) {
		free(c);
		return st;
	}
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		c->mass[i] = b->mass[i].value;
	*out = c;
	return PMM_OK;
}

void pmm_model_compiled_free(pmm_model_compiled *c)
{
	free(c);
}

void pmm_model_compiled_mass(const pmm_model_compiled *c,
			     double mass[PMM_MASS_COUNT])
{
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		mass[i] = c->mass[i];
}

/* ---- evaluation ---- */

static void monomials(const pmm_model_compiled *c, const double *x, double *m)
{
	m[0] = 1.0;
	for (size_t k = 1; k < c->nmono; k++)
		m[k] = m[c->par[k]] * x[c->fac[k]];
}

static void sums(const pmm_model_compiled *c, const double *m,
		 double f[PMM_EQ_COUNT])
{
	double x0 = 0, y0 = 0, n0 = 0, x1 = 0, y1 = 0, n1 = 0;
	for (size_t k = 0; k < c->nused; k += 2) {
		double m0 = m[c->uidx[k]], m1 = m[c->uidx[k + 1]];
		const double *c0 = c->ucoef[k], *c1 = c->ucoef[k + 1];
		x0 += c0[0] * m0;
		y0 += c0[1] * m0;
		n0 += c0[2] * m0;
		x1 += c1[0] * m1;
		y1 += c1[1] * m1;
		n1 += c1[2] * m1;
	}
	f[PMM_EQ_X] = x0 + x1;
	f[PMM_EQ_Y] = y0 + y1;
	f[PMM_EQ_N] = n0 + n1;
}

void pmm_model_eval(const pmm_model_compiled *c, const pmm_state *s,
		    double f[PMM_EQ_COUNT])
{
	double x[PMM_F_COUNT], m[MAX_MONO];
	pmm_term_state_factors(s, x);
	monomials(c, x, m);
	sums(c, m, f);
}

int pmm_model_eval_split(const pmm_model_compiled *c, const pmm_state *s,
			 double f[PMM_EQ_COUNT],
			 double a[PMM_EQ_COUNT][PMM_EQ_COUNT])
{
	pmm_state s0 = *s;
	s0.ud = s0.vd = s0.rd = 0.0;
	double x[PMM_F_COUNT], m[MAX_MONO];
	pmm_term_state_factors(&s0, x);
	monomials(c, x, m);
	sums(c, m, f);
	for (int i = 0; i < PMM_EQ_COUNT; i++)
		for (int j = 0; j < PMM_EQ_COUNT; j++)
			a[i][j] = 0.0;
	for (size_t k = 0; k < c->nacc; k++) {
		const acc_term *t = &c->acc[k];
		a[t->eq][t->acc] += t->coef * m[t->rest];
	}
	return c->nonlinear_acc ? PMM_EDATA : PMM_OK;
}
