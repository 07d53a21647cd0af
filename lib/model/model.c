/* The model container: conditions keyed by (h/T, Fn, regime), each with its
 * coefficient lists for X, Y and N, mass properties and approach speed, and
 * the model-wide ship data; the setters that keep it consistent, look-ups,
 * and the check that reports parity breaches and other doubtful content as
 * warnings. Files are lib/model_io.c, evaluation lib/model_eval.c. */
#include <pmm/model.h>

#include "grow.h"
#include "names.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct pmm_model {
	pmm_quantity ship[PMM_SHIP_COUNT];
	pmm_condition *cond;
	size_t ncond, capcond;
};

static pmm_quantity quantity_unset(void)
{
	pmm_quantity q = { NAN, PMM_SOURCE_NONE, NULL, 0 };
	return q;
}

pmm_model *pmm_model_new(void)
{
	pmm_model *m = calloc(1, sizeof *m);
	if (!m)
		return NULL;
	for (int i = 0; i < PMM_SHIP_COUNT; i++)
		m->ship[i] = quantity_unset();
	return m;
}

static void condition_free(pmm_condition *c)
{
	free(c->speed.note);
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		free(c->mass[i].note);
	for (int e = 0; e < PMM_EQ_COUNT; e++) {
		for (size_t k = 0; k < c->ncoef[e]; k++)
			free((char *)c->coef[e][k].note);
		free(c->coef[e]);
	}
}

void pmm_model_free(pmm_model *m)
{
	if (!m)
		return;
	for (int i = 0; i < PMM_SHIP_COUNT; i++)
		free(m->ship[i].note);
	for (size_t i = 0; i < m->ncond; i++)
		condition_free(&m->cond[i]);
	free(m->cond);
	free(m);
}

/* ---- quantities ---- */

static int valid_source(int source)
{
	return source >= PMM_SOURCE_NONE && source <= PMM_SOURCE_GIVEN;
}

/* Replaces q's note by a copy of note (NULL or "" for none). Line breaks
 * are refused: a note is one CSV field on one line. */
static int set_note(char **dst, const char *note)
{
	if (note && strpbrk(note, "\r\n"))
		return PMM_EINVAL;
	char *copy = NULL;
	if (note && note[0]) {
		copy = malloc(strlen(note) + 1);
		if (!copy)
			return PMM_ENOMEM;
		strcpy(copy, note);
	}
	free(*dst);
	*dst = copy;
	return PMM_OK;
}

static int set_quantity(pmm_quantity *q, double value, int source,
			const char *note, long line)
{
	if (!valid_source(source))
		return PMM_EINVAL;
	int st = set_note(&q->note, note);
	if (st)
		return st;
	q->value = value;
	q->source = source;
	q->line = line;
	return PMM_OK;
}

int pmm_model_set_ship(pmm_model *m, int which, double value, int source,
		       const char *note, long line)
{
	if (!m || which < 0 || which >= PMM_SHIP_COUNT || !isfinite(value) ||
	    value <= 0)
		return PMM_EINVAL;
	return set_quantity(&m->ship[which], value, source, note, line);
}

const pmm_quantity *pmm_model_ship(const pmm_model *m, int which)
{
	if (!m || which < 0 || which >= PMM_SHIP_COUNT)
		return NULL;
	return &m->ship[which];
}

/* ---- conditions ---- */

size_t pmm_model_condition_count(const pmm_model *m)
{
	return m ? m->ncond : 0;
}

const pmm_condition *pmm_model_condition(const pmm_model *m, size_t i)
{
	return m && i < m->ncond ? &m->cond[i] : NULL;
}

static pmm_condition *cond_mut(pmm_model *m, size_t i)
{
	return m && i < m->ncond ? &m->cond[i] : NULL;
}

int pmm_model_find(const pmm_model *m, double h_T, double Fn, int regime,
		   double tol, size_t *index)
{
	if (!m || !index)
		return PMM_EINVAL;
	double best = INFINITY;
	size_t at = 0;
	for (size_t i = 0; i < m->ncond; i++) {
		const pmm_condition *c = &m->cond[i];
		double dist = fmax(fabs(c->h_T - h_T), fabs(c->Fn - Fn));
		if (c->regime == regime && dist <= tol && dist < best) {
			best = dist;
			at = i;
		}
	}
	if (!isfinite(best))
		return PMM_ENOTFOUND;
	*index = at;
	return PMM_OK;
}

static int grow_conditions(pmm_model *m)
{
	pmm_condition *p = pmm_grow(m->cond, m->ncond, &m->capcond, sizeof *p, 4);
	if (!p)
		return PMM_ENOMEM;
	m->cond = p;
	return PMM_OK;
}

int pmm_model_add_condition(pmm_model *m, double h_T, double Fn, int regime,
			    size_t *index)
{
	if (!m || !isfinite(h_T) || h_T <= 0 || !isfinite(Fn) || Fn < 0 ||
	    (regime != PMM_REGIME_AHEAD && regime != PMM_REGIME_ASTERN))
		return PMM_EINVAL;
	size_t found = 0;
	if (pmm_model_find(m, h_T, Fn, regime, 0.0, &found) == PMM_OK) {
		if (index)
			*index = found;
		return PMM_EDATA;
	}
	int st = grow_conditions(m);
	if (st)
		return st;
	pmm_condition *c = &m->cond[m->ncond];
	memset(c, 0, sizeof *c);
	c->h_T = h_T;
	c->Fn = Fn;
	c->regime = regime;
	c->speed = quantity_unset();
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		c->mass[i] = quantity_unset();
	for (int i = 0; i < PMM_RANGE_COUNT; i++)
		c->range[i] = (pmm_range){ NAN, NAN, 0 };
	if (index)
		*index = m->ncond;
	m->ncond++;
	return PMM_OK;
}

int pmm_model_set_speed(pmm_model *m, size_t cond, double U0, int source,
			const char *note, long line)
{
	pmm_condition *c = cond_mut(m, cond);
	if (!c || isinf(U0) || (!isnan(U0) && U0 <= 0))
		return PMM_EINVAL;
	return set_quantity(&c->speed, U0, source, note, line);
}

int pmm_model_set_mass(pmm_model *m, size_t cond, int which, double value,
		       int source, const char *note, long line)
{
	pmm_condition *c = cond_mut(m, cond);
	if (!c || which < 0 || which >= PMM_MASS_COUNT || !isfinite(value))
		return PMM_EINVAL;
	return set_quantity(&c->mass[which], value, source, note, line);
}

/* ---- tested range ---- */

static const char *const range_names[PMM_RANGE_COUNT] = { "eta", "v", "r", "delta", "beta", "u" };

const char *pmm_model_range_name(int which)
{
	return pmm_name_at(range_names, PMM_RANGE_COUNT, which);
}

int pmm_model_set_range(pmm_model *m, size_t cond, int which, double lo,
			double hi, long line)
{
	pmm_condition *c = cond_mut(m, cond);
	if (!c || which < 0 || which >= PMM_RANGE_COUNT || isinf(lo) || isinf(hi))
		return PMM_EINVAL;
	pmm_range r = c->range[which];
	if (!isnan(lo))
		r.lo = lo;
	if (!isnan(hi))
		r.hi = hi;
	if (r.lo > r.hi)
		return PMM_EINVAL;
	r.line = line;
	c->range[which] = r;
	return PMM_OK;
}

int pmm_model_has_range(const pmm_condition *c)
{
	for (int i = 0; c && i < PMM_RANGE_COUNT; i++)
		if (!isnan(c->range[i].lo) && !isnan(c->range[i].hi))
			return 1;
	return 0;
}

/* ---- coefficients ---- */

static long coef_index(const pmm_condition *c, int eq, const pmm_term *t)
{
	for (size_t k = 0; k < c->ncoef[eq]; k++)
		if (pmm_term_equal(&c->coef[eq][k].term, t))
			return (long)k;
	return -1;
}

static int grow_coefs(pmm_condition *c, int eq)
{
	pmm_coef *p = pmm_grow(c->coef[eq], c->ncoef[eq], &c->cap_[eq], sizeof *p, 16);
	if (!p)
		return PMM_ENOMEM;
	c->coef[eq] = p;
	return PMM_OK;
}

static int valid_stat(double x)
{
	return isfinite(x) || isnan(x);
}

int pmm_model_set_coef(pmm_model *m, size_t cond, int eq, const pmm_coef *cf)
{
	pmm_condition *c = cond_mut(m, cond);
	if (!c || !cf || eq < 0 || eq >= PMM_EQ_COUNT ||
	    !isfinite(cf->value) || !valid_stat(cf->se) ||
	    !valid_stat(cf->t) || !valid_source(cf->source) ||
	    pmm_term_degree(&cf->term) > PMM_TERM_MAX_DEGREE)
		return PMM_EINVAL;
	char *note = NULL;
	int st = set_note(&note, cf->note);
	if (st)
		return st;
	long k = coef_index(c, eq, &cf->term);
	if (k < 0) {
		st = grow_coefs(c, eq);
		if (st) {
			free(note);
			return st;
		}
		k = (long)c->ncoef[eq]++;
	} else {
		free((char *)c->coef[eq][k].note);
	}
	c->coef[eq][k] = *cf;
	c->coef[eq][k].note = note;
	return PMM_OK;
}

int pmm_model_set(pmm_model *m, size_t cond, int eq, const char *term,
		  double value, int source)
{
	pmm_coef cf = { .value = value, .se = NAN, .t = NAN,
			.source = source, .note = NULL, .line = 0 };
	if (!term)
		return PMM_EINVAL;
	int st = pmm_term_parse(term, &cf.term, NULL);
	if (st)
		return st;
	return pmm_model_set_coef(m, cond, eq, &cf);
}

int pmm_model_remove_coef(pmm_model *m, size_t cond, int eq,
			  const pmm_term *t)
{
	pmm_condition *c = cond_mut(m, cond);
	if (!c || !t || eq < 0 || eq >= PMM_EQ_COUNT)
		return PMM_EINVAL;
	long k = coef_index(c, eq, t);
	if (k < 0)
		return PMM_ENOTFOUND;
	free((char *)c->coef[eq][k].note);
	size_t tail = c->ncoef[eq] - (size_t)k - 1;
	memmove(&c->coef[eq][k], &c->coef[eq][k + 1], tail * sizeof(pmm_coef));
	c->ncoef[eq]--;
	return PMM_OK;
}

const pmm_coef *pmm_model_find_coef(const pmm_model *m, size_t cond, int eq,
				    const pmm_term *t)
{
	const pmm_condition *c = pmm_model_condition(m, cond);
	if (!c || !t || eq < 0 || eq >= PMM_EQ_COUNT)
		return NULL;
	long k = coef_index(c, eq, t);
	return k >= 0 ? &c->coef[eq][k] : NULL;
}

int pmm_model_get(const pmm_model *m, size_t cond, int eq, const char *term,
		  double *value)
{
	if (!value || !term)
		return PMM_EINVAL;
	*value = 0.0;
	pmm_term t;
	int st = pmm_term_parse(term, &t, NULL);
	if (st)
		return st;
	if (!pmm_model_condition(m, cond) || eq < 0 || eq >= PMM_EQ_COUNT)
		return PMM_EINVAL;
	const pmm_coef *c = pmm_model_find_coef(m, cond, eq, &t);
	if (!c)
		return PMM_ENOTFOUND;
	*value = c->value;
	return PMM_OK;
}

/* ---- check ---- */

typedef struct issue_sink {
	pmm_model_issue *out;
	size_t cap, count;
} issue_sink;

static void report(issue_sink *s, int kind, size_t cond, int eq,
		   const pmm_term *t, long line, const char *fmt, ...)
	__attribute__((format(printf, 7, 8)));

static void report(issue_sink *s, int kind, size_t cond, int eq,
		   const pmm_term *t, long line, const char *fmt, ...)
{
	if (s->count < s->cap) {
		pmm_model_issue *is = &s->out[s->count];
		is->kind = kind;
		is->condition = cond;
		is->equation = eq;
		is->term = t ? *t : pmm_term_constant();
		is->line = line;
		va_list ap;
		va_start(ap, fmt);
		vsnprintf(is->text, sizeof is->text, fmt, ap);
		va_end(ap);
	}
	s->count++;
}

static const char *regime_name(int regime)
{
	return regime == PMM_REGIME_ASTERN ? "astern" : "ahead";
}

static void check_coef(issue_sink *s, const pmm_condition *c, size_t ci,
		       int eq, const pmm_coef *cf)
{
	char name[PMM_TERM_TEXT_MAX];
	pmm_term_format(&cf->term, eq, PMM_TERM_TEXT, name, sizeof name);
	if (!pmm_term_admissible(&cf->term, eq))
		report(s, PMM_ISSUE_PARITY, ci, eq, &cf->term, cf->line,
		       "%s (h/T %g, Fn %g, %s) is %s in (v, r, delta): not admissible in %c",
		       name, c->h_T, c->Fn, regime_name(c->regime),
		       pmm_term_parity(&cf->term) > 0 ? "even" : "odd",
		       "XYN"[eq]);
	if (pmm_term_accel_degree(&cf->term) > 1)
		report(s, PMM_ISSUE_ACCEL, ci, eq, &cf->term, cf->line,
		       "%s is not linear in the accelerations: equations of motion cannot be solved for them",
		       name);
	if (isfinite(cf->se) && isfinite(cf->t) && cf->se > 0) {
		double want = cf->value / cf->se;
		if (fabs(cf->t - want) > 1e-6 * fmax(1.0, fabs(want)))
			report(s, PMM_ISSUE_TRATIO, ci, eq, &cf->term,
			       cf->line, "%s: t ratio %g differs from value/se = %g",
			       name, cf->t, want);
	}
}

static void check_condition(issue_sink *s, const pmm_model *m, size_t ci)
{
	static const char *const mass_names[PMM_MASS_COUNT] = { "m'", "I'z",
								"x'G" };
	const pmm_condition *c = &m->cond[ci];
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		if (isnan(c->mass[i].value))
			report(s, PMM_ISSUE_MASS, ci, PMM_EQ_NONE, NULL,
			       c->speed.line, "condition h/T %g, Fn %g, %s lacks %s",
			       c->h_T, c->Fn, regime_name(c->regime),
			       mass_names[i]);
	if (c->regime == PMM_REGIME_ASTERN) {
		int has_ahead = 0;
		for (size_t j = 0; j < m->ncond; j++)
			has_ahead |= m->cond[j].regime == PMM_REGIME_AHEAD &&
				     m->cond[j].h_T == c->h_T;
		if (!has_ahead)
			report(s, PMM_ISSUE_OVERLAY, ci, PMM_EQ_NONE, NULL,
			       c->speed.line,
			       "astern condition h/T %g, Fn %g has no ahead condition at the same h/T to overlay",
			       c->h_T, c->Fn);
	}
	for (int eq = 0; eq < PMM_EQ_COUNT; eq++)
		for (size_t k = 0; k < c->ncoef[eq]; k++)
			check_coef(s, c, ci, eq, &c->coef[eq][k]);
}

int pmm_model_check(const pmm_model *m, pmm_model_issue *out, size_t cap,
		    size_t *count)
{
	if (!m || !count || (cap > 0 && !out))
		return PMM_EINVAL;
	issue_sink s = { out, cap, 0 };
	for (size_t i = 0; i < m->ncond; i++)
		check_condition(&s, m, i);
	*count = s.count;
	return PMM_OK;
}

/* ---- a one-condition copy (pmm_model_copy_condition) ---- */

static int copy_one(const pmm_model *m, size_t ci, pmm_model *dst)
{
	const pmm_condition *c = pmm_model_condition(m, ci);
	size_t k;
	int st = pmm_model_add_condition(dst, c->h_T, c->Fn, c->regime, &k);
	if (st)
		return st;
	if (isfinite(c->speed.value))
		st = pmm_model_set_speed(dst, k, c->speed.value, c->speed.source, NULL, 0);
	for (int i = 0; !st && i < PMM_MASS_COUNT; i++)
		if (isfinite(c->mass[i].value))
			st = pmm_model_set_mass(dst, k, i, c->mass[i].value, c->mass[i].source, NULL, 0);
	for (int i = 0; !st && i < PMM_RANGE_COUNT; i++) /* the tested range, for the range warnings */
		if (!isnan(c->range[i].lo) && !isnan(c->range[i].hi))
			st = pmm_model_set_range(dst, k, i, c->range[i].lo, c->range[i].hi, 0);
	for (int eq = 0; !st && eq < PMM_EQ_COUNT; eq++)
		for (size_t j = 0; !st && j < c->ncoef[eq]; j++) {
			pmm_coef cf = c->coef[eq][j];
			cf.note = NULL;
			st = pmm_model_set_coef(dst, k, eq, &cf);
		}
	return st;
}

int pmm_model_copy_condition(const pmm_model *m, size_t cond, pmm_model **out)
{
	*out = NULL;
	const pmm_condition *c = m ? pmm_model_condition(m, cond) : NULL;
	if (!c)
		return PMM_EINVAL;
	pmm_model *d = pmm_model_new();
	if (!d)
		return PMM_ENOMEM;
	int st = PMM_OK;
	for (int i = 0; !st && i < PMM_SHIP_COUNT; i++) {
		const pmm_quantity *q = pmm_model_ship(m, i);
		if (q && q->value > 0.0)
			st = pmm_model_set_ship(d, i, q->value, q->source, NULL, 0);
	}
	if (!st)
		st = copy_one(m, cond, d);
	for (size_t i = 0; !st && i < pmm_model_condition_count(m); i++) {
		const pmm_condition *o = pmm_model_condition(m, i);
		if (i != cond && c->regime == PMM_REGIME_AHEAD && o->regime == PMM_REGIME_ASTERN &&
		    o->h_T == c->h_T)
			st = copy_one(m, i, d);
	}
	if (st) {
		pmm_model_free(d);
		return st;
	}
	*out = d;
	return PMM_OK;
}
