/* Term selection, the common part: checks the options and the design, applies
 * the parity rule, resolves forced terms and the hierarchy parents of each
 * candidate, drops aliased candidates (saying so), and fits and records the
 * models a search visits, so that the searches themselves (select_step.c,
 * select_subsets.c) only decide which model comes next. Every model on a
 * path is refitted by the dense engine, so a report can print the full
 * Table-2 statistics of each one. */
#include "select_private.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pmm_select_defaults(pmm_select_opts *o)
{
	if (!o)
		return;
	memset(o, 0, sizeof *o);
	o->method = PMM_SELECT_BACKWARD;
	o->criterion = PMM_CRIT_BIC;
	o->alpha = PMM_SELECT_ALPHA_DEFAULT;
	o->p_enter = PMM_SELECT_P_ENTER_DEFAULT;
	o->p_remove = PMM_SELECT_P_REMOVE_DEFAULT;
	o->hierarchy = 0;
	o->parity = 1;
	o->force_in = NULL;
	o->force_out = NULL;
	o->intercept_col = -1;
	o->best_per_size = PMM_SELECT_BEST_PER_SIZE_DEFAULT;
	o->max_steps = PMM_SELECT_MAX_STEPS_DEFAULT;
	o->max_size = 0;
}

void pmm_select_result_free(pmm_select_result *r)
{
	if (!r)
		return;
	for (size_t i = 0; i < r->nstep; i++) {
		free(r->step[i].in);
		pmm_regress_result_free(r->step[i].fit);
	}
	free(r->step);
	free(r);
}

/* ---- small helpers shared by the searches ---- */

size_t pmm_select_count_(const unsigned char *in, size_t p)
{
	size_t k = 0;
	for (size_t j = 0; j < p; j++)
		k += in[j] != 0;
	return k;
}

size_t pmm_select_coef_index_(const unsigned char *in, size_t j)
{
	size_t i = 0;
	for (size_t l = 0; l < j; l++)
		i += in[l] != 0;
	return i;
}

static int is_parent(const pmm_select_ctx_ *c, size_t child, size_t j)
{
	for (size_t i = 0; i < c->npar[child]; i++)
		if (c->par[child * PMM_F_COUNT + i] == j)
			return 1;
	return 0;
}

int pmm_select_removable_(const pmm_select_ctx_ *c, const unsigned char *in, size_t j)
{
	if (!in[j] || c->forced[j])
		return 0;
	if (!c->o.hierarchy)
		return 1;
	for (size_t l = 0; l < c->p; l++)
		if (in[l] && is_parent(c, l, j))
			return 0;
	return 1;
}

int pmm_select_addable_(const pmm_select_ctx_ *c, const unsigned char *in, size_t j)
{
	if (in[j] || !c->elig[j])
		return 0;
	if (!c->o.hierarchy)
		return 1;
	for (size_t i = 0; i < c->npar[j]; i++)
		if (!in[c->par[j * PMM_F_COUNT + i]])
			return 0;
	return 1;
}

long pmm_select_visited_(const pmm_select_result *r, const unsigned char *in)
{
	for (size_t s = 0; s < r->nstep; s++)
		if (memcmp(r->step[s].in, in, r->p) == 0)
			return (long)s;
	return -1;
}

void pmm_select_text_(char *buf, size_t size, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, size, fmt, ap);
	va_end(ap);
}

/* ---- fitting one model ---- */

/* The empty model has no columns for the dense engine: its "fit" is
 * written here, with the statistics that have a meaning. */
static pmm_regress_result *empty_fit(const pmm_select_ctx_ *c)
{
	size_t n = c->n;
	const double *y = c->d->y;
	pmm_regress_result *f = calloc(1, sizeof *f);
	if (!f)
		return NULL;
	f->fitted = calloc(n, sizeof *f->fitted);
	f->resid = malloc(n * sizeof *f->resid);
	f->leverage = calloc(n, sizeof *f->leverage);
	if (!f->fitted || !f->resid || !f->leverage) {
		pmm_regress_result_free(f);
		return NULL;
	}
	double yty = 0.0;
	for (size_t i = 0; i < n; i++) {
		f->resid[i] = y[i];
		yty += y[i] * y[i];
	}
	f->method = PMM_REGRESS_DENSE;
	f->status = PMM_OK;
	f->n = n;
	f->df_resid = n;
	f->convention = PMM_REGRESS_UNCENTRED;
	f->alpha = c->o.alpha;
	f->rank_tol = NAN;
	f->rss = f->tss = yty;
	f->s = sqrt(yty / (double)n);
	f->f = f->f_p = f->f_crit = f->t_crit = f->cond = NAN;
	f->f_df2 = (double)n;
	f->aic = f->bic = (double)n * log(yty / (double)n);
	f->press = yty;
	f->cond_warn = PMM_REGRESS_COND_WARN_DEFAULT;
	f->vif_warn = PMM_REGRESS_VIF_WARN_DEFAULT;
	return f;
}

int pmm_select_fit_(pmm_select_ctx_ *c, const unsigned char *in, pmm_regress_result **fit)
{
	const pmm_design *d = c->d;
	size_t n = c->n, p = c->p, k = 0;
	*fit = NULL;
	for (size_t j = 0; j < p; j++)
		if (in[j])
			c->cols[k++] = j;
	if (k == 0) {
		*fit = empty_fit(c);
		return *fit ? PMM_OK : PMM_ENOMEM;
	}
	pmm_regress_input ri = {0};
	ri.n = n;
	ri.p = k;
	ri.y = d->y;
	for (size_t l = 0; l < k; l++)
		c->names[l] = d->name[c->cols[l]];
	ri.names = c->names;
	ri.alpha = c->o.alpha;
	int ic = c->o.intercept_col;
	if (ic >= 0 && in[ic]) {
		ri.has_intercept = 1;
		ri.intercept_col = pmm_select_coef_index_(in, (size_t)ic);
	}
	int refine = 0;
	int status = pmm_select_refit_(c, in, &ri, fit, &refine);
	if (status != PMM_OK || *fit)
		return status == PMM_ESINGULAR ? PMM_OK : status;
	if (refine) /* the rule has spoken: straight to the refined fit */
		ri.flags |= PMM_REGRESS_ALWAYS_REFINE;
	for (size_t i = 0; i < n; i++)
		for (size_t l = 0; l < k; l++)
			c->xs[i * k + l] = d->X[i * p + c->cols[l]];
	ri.X = c->xs;
	status = pmm_regress_dense(&ri, fit, c->err);
	return status == PMM_ESINGULAR ? PMM_OK : status;
}

static int grow_path(pmm_select_ctx_ *c)
{
	pmm_select_result *r = c->res;
	if (r->nstep < c->cap)
		return PMM_OK;
	size_t cap = c->cap ? 2 * c->cap : 16;
	pmm_select_step *s = realloc(r->step, cap * sizeof *s);
	if (!s)
		return PMM_ENOMEM;
	r->step = s;
	c->cap = cap;
	return PMM_OK;
}

int pmm_select_push_(pmm_select_ctx_ *c, const unsigned char *in, int changed,
		     int added, double stat, double p_value, const char *fmt, ...)
{
	if (grow_path(c) != PMM_OK)
		return PMM_ENOMEM;
	pmm_select_step *s = &c->res->step[c->res->nstep];
	memset(s, 0, sizeof *s);
	s->in = malloc(c->p);
	if (!s->in)
		return PMM_ENOMEM;
	memcpy(s->in, in, c->p);
	int status = PMM_OK;
	if (!c->rss_only && c->full && memcmp(in, c->elig, c->p) == 0) { /* drop_aliased fitted it */
		s->fit = c->full;
		c->full = NULL;
	} else if (!c->rss_only) {
		status = pmm_select_fit_(c, in, &s->fit);
	}
	if (status != PMM_OK) {
		free(s->in);
		return status;
	}
	s->k = pmm_select_count_(in, c->p);
	s->criterion = NAN;
	s->changed = changed;
	s->added = added;
	s->stat = stat;
	s->p_value = p_value;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(s->why, sizeof s->why, fmt, ap);
	va_end(ap);
	c->res->nstep++;
	return PMM_OK;
}

/* ---- options and candidates ---- */

static double or_default(double v, double def)
{
	return v != 0.0 ? v : def;
}

static int resolve_opts(const pmm_design *d, const pmm_select_opts *given,
			pmm_select_opts *o, int refuse_cycling, pmm_error *err)
{
	if (given)
		*o = *given;
	else
		pmm_select_defaults(o);
	o->alpha = or_default(o->alpha, PMM_SELECT_ALPHA_DEFAULT);
	o->p_enter = or_default(o->p_enter, PMM_SELECT_P_ENTER_DEFAULT);
	o->p_remove = or_default(o->p_remove, PMM_SELECT_P_REMOVE_DEFAULT);
	if (o->best_per_size == 0)
		o->best_per_size = PMM_SELECT_BEST_PER_SIZE_DEFAULT;
	if (o->max_steps == 0)
		o->max_steps = PMM_SELECT_MAX_STEPS_DEFAULT;
	if ((unsigned)o->method > PMM_SELECT_SUBSETS)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: unknown method %d", (int)o->method);
	if ((unsigned)o->criterion > PMM_CRIT_PRESS)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: unknown criterion %d", (int)o->criterion);
	if (!(o->alpha > 0.0 && o->alpha < 1.0))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: alpha %g not in (0, 1)", o->alpha);
	if (!(o->p_enter > 0.0 && o->p_enter < 1.0) ||
	    !(o->p_remove > 0.0 && o->p_remove <= 1.0))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: p_enter %g must be in (0, 1) and p_remove %g in (0, 1]",
				     o->p_enter, o->p_remove);
	if (refuse_cycling && o->method == PMM_SELECT_STEPWISE && o->p_remove < o->p_enter)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: p_remove %g < p_enter %g: a term could enter and "
				     "leave again forever (the stepwise search needs "
				     "p_enter <= p_remove)", o->p_remove, o->p_enter);
	if (o->intercept_col < -1 || (o->intercept_col >= 0 && (size_t)o->intercept_col >= d->p))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: intercept column %d out of range (p = %zu)",
				     o->intercept_col, d->p);
	for (size_t j = 0; j < d->p; j++)
		if (o->force_in && o->force_in[j] && o->force_out && o->force_out[j])
			return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
					     "select: term %s is forced both in and out",
					     d->name[j]);
	return PMM_OK;
}

static int check_design(const pmm_design *d, pmm_error *err)
{
	if (!d->X || !d->y || !d->name || !d->term || d->p == 0)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: the design has no columns or no data");
	if (d->n == 0)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0, "select: the design has no rows");
	return PMM_OK;
}

static int check_parity(const pmm_design *d, pmm_error *err)
{
	static const char eqname[] = "XYN";
	for (size_t j = 0; j < d->p; j++)
		if (!pmm_term_admissible(&d->term[j], d->eq))
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "select: term %s breaks the parity rule of the %c "
					     "equation (%s in (v, r, d))", d->name[j],
					     d->eq >= 0 && d->eq < 3 ? eqname[d->eq] : '?',
					     d->eq == PMM_EQ_X ? "X is even" : "Y and N are odd");
	return PMM_OK;
}

/* The one-factor-fewer terms of column j that are admissible in the
 * equation and eligible candidates. The constant is nobody's parent: like
 * the intercept of R's marginality rule it is not a margin of v, and in Y
 * and N it is the propeller-asymmetry term, unrelated to v or r. */
static void find_parents(pmm_select_ctx_ *c, size_t j)
{
	const pmm_design *d = c->d;
	const pmm_term *t = &d->term[j];
	c->npar[j] = 0;
	if (pmm_term_degree(t) < 2)
		return;
	for (int f = 0; f < PMM_F_COUNT; f++) {
		if (t->e[f] == 0)
			continue;
		pmm_term q = *t;
		q.e[f]--;
		if (!pmm_term_admissible(&q, d->eq))
			continue;
		for (size_t l = 0; l < c->p; l++)
			if (l != j && c->elig[l] && pmm_term_equal(&d->term[l], &q)) {
				c->par[j * PMM_F_COUNT + c->npar[j]++] = l;
				break;
			}
	}
}

/* Under hierarchy a forced-in term brings its parents (and theirs) in. */
static size_t close_forced(pmm_select_ctx_ *c)
{
	size_t added = 0;
	for (int again = 1; again;) {
		again = 0;
		for (size_t j = 0; j < c->p; j++)
			for (size_t i = 0; c->forced[j] && i < c->npar[j]; i++) {
				size_t q = c->par[j * PMM_F_COUNT + i];
				if (!c->forced[q]) {
					c->forced[q] = 1;
					added++;
					again = 1;
				}
			}
	}
	return added;
}

static void append_note(pmm_select_ctx_ *c, const char *fmt, const char *name)
{
	size_t len = strlen(c->start_note);
	if (len < sizeof c->start_note - 1)
		pmm_select_text_(c->start_note + len, sizeof c->start_note - len, fmt, name);
}

/* Fits all eligible candidates; aliased ones leave the candidate set. */
static int drop_aliased(pmm_select_ctx_ *c)
{
	pmm_regress_result *full = NULL;
	int status = pmm_select_fit_(c, c->elig, &full);
	if (status != PMM_OK)
		return status;
	int first = 1;
	for (size_t a = 0; a < full->n_aliased; a++) {
		size_t col = 0, pos = full->aliased[a];
		for (size_t j = 0, i = 0; j < c->p; j++)
			if (c->elig[j] && i++ == pos)
				col = j;
		if (c->forced[col]) {
			pmm_regress_result_free(full);
			return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
					     "select: forced-in term %s is aliased with the other "
					     "candidates", c->d->name[col]);
		}
		c->elig[col] = 0;
		append_note(c, first ? "; aliased, dropped: %s" : ", %s", c->d->name[col]);
		first = 0;
	}
	if (!first) { /* the full model without them: for Cp */
		pmm_regress_result_free(full);
		status = pmm_select_fit_(c, c->elig, &full);
		if (status != PMM_OK)
			return status;
	}
	c->rss_full = full->rss;
	c->df_full = full->df_resid;
	c->full = full; /* for the step that visits this model */
	return PMM_OK;
}

static int build_candidates(pmm_select_ctx_ *c)
{
	const pmm_select_opts *o = &c->o;
	for (size_t j = 0; j < c->p; j++) {
		c->elig[j] = !(o->force_out && o->force_out[j]);
		c->forced[j] = o->force_in && o->force_in[j];
	}
	size_t ne = pmm_select_count_(c->elig, c->p);
	if (ne == 0)
		return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
				     "select: every candidate is forced out");
	if (c->n <= ne)
		return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
				     "select: too few rows: %zu rows for %zu candidate terms "
				     "(the full model needs n > p)", c->n, ne);
	if (o->hierarchy) {
		for (size_t j = 0; j < c->p; j++)
			find_parents(c, j);
		if (close_forced(c) > 0)
			append_note(c, "%s", "; parents of forced-in terms forced in");
	}
	int status = drop_aliased(c);
	if (status != PMM_OK || !o->hierarchy)
		return status;
	for (size_t j = 0; j < c->p; j++) /* parents among what is left */
		find_parents(c, j);
	return PMM_OK;
}

/* ---- the entry points ---- */

static void free_ctx(pmm_select_ctx_ *c)
{
	free(c->elig);
	free(c->forced);
	free(c->par);
	free(c->npar);
	free(c->xs);
	free(c->names);
	free(c->cols);
	free(c->tmp);
	pmm_select_refit_free_(c);
	pmm_regress_result_free(c->full);
	pmm_regress_ws_free(c->ws);
}

static int alloc_ctx(pmm_select_ctx_ *c, const pmm_design *d)
{
	size_t p = d->p;
	c->d = d;
	c->n = d->n;
	c->p = p;
	c->elig = calloc(p, 1);
	c->forced = calloc(p, 1);
	c->par = calloc(p * PMM_F_COUNT, sizeof *c->par);
	c->npar = calloc(p, 1);
	c->xs = malloc(d->n * p * sizeof *c->xs);
	c->names = calloc(p, sizeof *c->names);
	c->cols = calloc(p, sizeof *c->cols);
	c->tmp = calloc(p, 1);
	c->res = calloc(1, sizeof *c->res);
	if (!c->elig || !c->forced || !c->par || !c->npar || !c->xs || !c->names ||
	    !c->cols || !c->tmp || !c->res)
		return PMM_ENOMEM;
	c->res->p = p;
	return PMM_OK;
}

/* PMM_SELECT_NONE: the candidates as given (without the forced-out ones). */
static int fit_as_given(pmm_select_ctx_ *c)
{
	const pmm_select_opts *o = &c->o;
	for (size_t j = 0; j < c->p; j++)
		c->elig[j] = !(o->force_out && o->force_out[j]);
	if (c->n <= pmm_select_count_(c->elig, c->p))
		return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
				     "select: too few rows: %zu rows for %zu terms", c->n,
				     pmm_select_count_(c->elig, c->p));
	int status = pmm_select_push_(c, c->elig, -1, 0, NAN, NAN, "the %zu candidates as given",
				      pmm_select_count_(c->elig, c->p));
	if (status != PMM_OK)
		return status;
	c->res->chosen = 0;
	const pmm_regress_result *f = c->res->step[0].fit;
	if (f->status == PMM_ESINGULAR) {
		pmm_select_text_(c->res->why, sizeof c->res->why,
			 "no selection; the candidates are rank deficient (rank %zu of %zu)",
			 f->rank, f->ncol);
		return PMM_ESINGULAR;
	}
	pmm_select_text_(c->res->why, sizeof c->res->why, "no selection: the candidates as given");
	return PMM_OK;
}

static int run_method(pmm_select_ctx_ *c)
{
	if (c->o.method == PMM_SELECT_NONE)
		return fit_as_given(c);
	int status = build_candidates(c);
	if (status != PMM_OK)
		return status;
	switch (c->o.method) {
	case PMM_SELECT_BACKWARD:
		return pmm_select_backward_(c);
	case PMM_SELECT_FORWARD:
		return pmm_select_forward_(c, 0);
	case PMM_SELECT_STEPWISE:
		return pmm_select_forward_(c, 1);
	default:
		return pmm_select_subsets_(c);
	}
}

static int select_impl(const pmm_design *d, const pmm_select_opts *o,
		       pmm_select_result **out, pmm_error *err, int refuse_cycling,
		       int exhaustive, int rss_only, int refit)
{
	if (!out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "select: NULL result pointer");
	*out = NULL;
	if (!d)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "select: NULL design");
	int status = check_design(d, err);
	pmm_select_ctx_ c = {0};
	if (status == PMM_OK)
		status = resolve_opts(d, o, &c.o, refuse_cycling, err);
	if (status == PMM_OK && c.o.parity)
		status = check_parity(d, err);
	if (status != PMM_OK)
		return status;
	c.err = err;
	c.exhaustive = exhaustive;
	c.rss_only = rss_only;
	c.refit = refit;
	status = alloc_ctx(&c, d);
	if (status == PMM_OK)
		status = run_method(&c);
	free_ctx(&c);
	if (status == PMM_OK || (status == PMM_ESINGULAR && c.o.method == PMM_SELECT_NONE)) {
		*out = c.res;
		return status;
	}
	if (status == PMM_ENOMEM)
		pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "select: out of memory");
	pmm_select_result_free(c.res);
	return status;
}

int pmm_select(const pmm_design *d, const pmm_select_opts *o, pmm_select_result **out,
	       pmm_error *err)
{
	return select_impl(d, o, out, err, 1, 0, 0, 0);
}

int pmm_select_run_(const pmm_design *d, const pmm_select_opts *o,
		    pmm_select_result **out, pmm_error *err)
{
	return select_impl(d, o, out, err, 0, 0, 0, 0);
}

int pmm_select_run_exhaustive_(const pmm_design *d, const pmm_select_opts *o,
			       pmm_select_result **out, pmm_error *err)
{
	return select_impl(d, o, out, err, 1, 1, 0, 0);
}

int pmm_select_run_scratch_(const pmm_design *d, const pmm_select_opts *o,
			    pmm_select_result **out, pmm_error *err)
{
	return select_impl(d, o, out, err, 1, 0, 0, PMM_REFIT_SCRATCH_);
}

int pmm_select_run_updated_(const pmm_design *d, const pmm_select_opts *o,
			    pmm_select_result **out, pmm_error *err)
{
	return select_impl(d, o, out, err, 1, 0, 0, PMM_REFIT_UPDATED_);
}

int pmm_select_run_rss_only_(const pmm_design *d, const pmm_select_opts *o,
			     pmm_select_result **out, pmm_error *err)
{
	pmm_select_opts r;
	if (o)
		r = *o;
	else
		pmm_select_defaults(&r);
	if (r.method != PMM_SELECT_SUBSETS || r.criterion == PMM_CRIT_PRESS) {
		if (out)
			*out = NULL;
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: the RSS-only search is all subsets by an RSS criterion");
	}
	return select_impl(d, &r, out, err, 1, 0, 1, 0);
}
