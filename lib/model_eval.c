/* Fast evaluation of a model condition: compile once, evaluate many times.
 *
 * Compiling turns the terms of X, Y and N into one table of distinct
 * monomials, ordered so that each is an earlier one times one factor
 * (vrr = vr * r, vr = v * r, v = 1 * v), plus per equation an index list
 * into that table with the coefficients. An evaluation is then one multiply
 * per monomial and one multiply-add per term, with no parsing, no pow() and
 * no branches on term shape; Y and N, which share most terms, share their
 * monomials. The sums run in four interleaved accumulators to cut the
 * floating-point add latency chain. The overlay merge (the astern X block
 * replacing its terms of the ahead condition) happens here, at compile
 * time. */
#include <pmm/model.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_MONO 1024
#define MAX_TERMS 1024 /* per equation, after padding to a multiple of 4 */

typedef struct acc_term {
	int eq, acc;           /* equation, acceleration 0 u. 1 v. 2 r. */
	unsigned short rest;   /* monomial of the term without the acceleration */
	double coef;
} acc_term;

struct pmm_model_compiled {
	size_t nmono;
	unsigned short par[MAX_MONO]; /* mono[k] = mono[par[k]] * x[fac[k]] */
	unsigned char fac[MAX_MONO];
	size_t nterm[PMM_EQ_COUNT];
	unsigned short idx[PMM_EQ_COUNT][MAX_TERMS];
	double coef[PMM_EQ_COUNT][MAX_TERMS];
	size_t nacc;
	acc_term acc[3 * MAX_TERMS];
	int nonlinear_acc;
	double mass[PMM_MASS_COUNT];
	pmm_term mono[MAX_MONO]; /* compile-time only: the monomials */
};

/* Index of monomial t, adding it (and its chain of parents) if new; -1 when
 * the table is full. */
static long mono_index(pmm_model_compiled *c, const pmm_term *t)
{
	for (size_t k = 0; k < c->nmono; k++)
		if (pmm_term_equal(&c->mono[k], t))
			return (long)k;
	int last = PMM_F_COUNT - 1;
	while (last >= 0 && t->e[last] == 0)
		last--;
	pmm_term parent = *t;
	parent.e[last]--; /* t is not the constant: that is mono[0] */
	long p = mono_index(c, &parent);
	if (p < 0 || c->nmono == MAX_MONO)
		return -1;
	c->mono[c->nmono] = *t;
	c->par[c->nmono] = (unsigned short)p;
	c->fac[c->nmono] = (unsigned char)last;
	return (long)c->nmono++;
}

static int add_term(pmm_model_compiled *c, int eq, const pmm_term *t,
		    double coef)
{
	if (c->nterm[eq] + 4 > MAX_TERMS)
		return PMM_ERANGE;
	long k = mono_index(c, t);
	if (k < 0)
		return PMM_ERANGE;
	c->idx[eq][c->nterm[eq]] = (unsigned short)k;
	c->coef[eq][c->nterm[eq]] = coef;
	c->nterm[eq]++;
	return PMM_OK;
}

/* Records a term's share of the added-mass matrix a[eq][acc]. */
static int add_accel(pmm_model_compiled *c, int eq, const pmm_term *t,
		     double coef)
{
	static const int acc_factor[3] = { PMM_F_UD, PMM_F_VD, PMM_F_RD };
	int degree = pmm_term_accel_degree(t);
	if (degree == 0)
		return PMM_OK;
	if (degree > 1) {
		c->nonlinear_acc = 1;
		return PMM_OK;
	}
	for (int j = 0; j < 3; j++) {
		if (t->e[acc_factor[j]] == 0)
			continue;
		pmm_term rest = *t;
		rest.e[acc_factor[j]] = 0;
		long k = mono_index(c, &rest);
		if (k < 0)
			return PMM_ERANGE;
		acc_term *a = &c->acc[c->nacc++];
		a->eq = eq;
		a->acc = j;
		a->rest = (unsigned short)k;
		a->coef = coef;
	}
	return PMM_OK;
}

/* The coefficient the compiled model uses for base term k of eq: the
 * overlay's value when the overlay has the same term. */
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

static int add_both(pmm_model_compiled *c, int eq, const pmm_term *t,
		    double v)
{
	int st = add_term(c, eq, t, v);
	return st ? st : add_accel(c, eq, t, v);
}

static int compile_equation(pmm_model_compiled *c, int eq,
			    const pmm_condition *base, const pmm_condition *ov)
{
	int st = PMM_OK;
	for (size_t k = 0; !st && k < base->ncoef[eq]; k++) {
		const pmm_coef *cf = &base->coef[eq][k];
		st = add_both(c, eq, &cf->term, merged_value(ov, eq, cf));
	}
	for (size_t k = 0; !st && ov && k < ov->ncoef[eq]; k++) {
		const pmm_coef *cf = &ov->coef[eq][k];
		if (!in_condition(base, eq, &cf->term))
			st = add_both(c, eq, &cf->term, cf->value);
	}
	while (!st && c->nterm[eq] % 4) /* pad: 0 * mono[0] = 0 */
		st = add_term(c, eq, &c->mono[0], 0.0);
	return st;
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
	if (!c)
		return PMM_ENOMEM;
	c->nmono = 1; /* mono[0] is the constant 1 */
	int st = PMM_OK;
	for (int eq = 0; !st && eq < PMM_EQ_COUNT; eq++)
		st = compile_equation(c, eq, b, ov);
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

static double dot(const pmm_model_compiled *c, int eq, const double *m)
{
	const unsigned short *idx = c->idx[eq];
	const double *coef = c->coef[eq];
	double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
	for (size_t k = 0; k < c->nterm[eq]; k += 4) {
		a0 += coef[k] * m[idx[k]];
		a1 += coef[k + 1] * m[idx[k + 1]];
		a2 += coef[k + 2] * m[idx[k + 2]];
		a3 += coef[k + 3] * m[idx[k + 3]];
	}
	return (a0 + a1) + (a2 + a3);
}

void pmm_model_eval(const pmm_model_compiled *c, const pmm_state *s,
		    double f[PMM_EQ_COUNT])
{
	double x[PMM_F_COUNT], m[MAX_MONO];
	pmm_state_factors(s, x);
	monomials(c, x, m);
	f[PMM_EQ_X] = dot(c, PMM_EQ_X, m);
	f[PMM_EQ_Y] = dot(c, PMM_EQ_Y, m);
	f[PMM_EQ_N] = dot(c, PMM_EQ_N, m);
}

int pmm_model_eval_split(const pmm_model_compiled *c, const pmm_state *s,
			 double f[PMM_EQ_COUNT],
			 double a[PMM_EQ_COUNT][PMM_EQ_COUNT])
{
	pmm_state s0 = *s;
	s0.ud = s0.vd = s0.rd = 0.0;
	double x[PMM_F_COUNT], m[MAX_MONO];
	pmm_state_factors(&s0, x);
	monomials(c, x, m);
	for (int eq = 0; eq < PMM_EQ_COUNT; eq++) {
		f[eq] = dot(c, eq, m);
		for (int j = 0; j < PMM_EQ_COUNT; j++)
			a[eq][j] = 0.0;
	}
	for (size_t k = 0; k < c->nacc; k++) {
		const acc_term *t = &c->acc[k];
		a[t->eq][t->acc] += t->coef * m[t->rest];
	}
	return c->nonlinear_acc ? PMM_EDATA : PMM_OK;
}
