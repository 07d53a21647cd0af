/* Term selection, the common part: checks the options and the design, applies
 * the parity rule, resolves forced terms and the hierarchy parents of each
 * candidate, folds the eta-children of constant eta into their parents and
 * drops aliased candidates (saying so), and fits and records the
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

void pmm_select_default(pmm_select_opts *o)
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
	o->eta_tol = PMM_SELECT_ETA_TOL_DEFAULT;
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
	free(r->eta_alias);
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
		pmm_select_default(o);
	o->alpha = or_default(o->alpha, PMM_SELECT_ALPHA_DEFAULT);
	o->p_enter = or_default(o->p_enter, PMM_SELECT_P_ENTER_DEFAULT);
	o->p_remove = or_default(o->p_remove, PMM_SELECT_P_REMOVE_DEFAULT);
	o->eta_tol = or_default(o->eta_tol, PMM_SELECT_ETA_TOL_DEFAULT);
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
	if (isnan(o->eta_tol))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: eta tolerance is NaN (negative switches the rule off)");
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

/* ---- eta-children of constant eta ---- */

/* Whether child column j is factor x parent column l over the rows, to
 * within the tolerance (pmm_select_eta_alias); fills a when it is. */
static int eta_constant(const pmm_design *d, size_t j, size_t l, double tol, pmm_select_eta_alias *a)
{
	const size_t p = d->p;
	double pp = 0.0, pc = 0.0, cc = 0.0, big = 0.0;
	for (size_t i = 0; i < d->n; i++) {
		const double x = d->X[i * p + l], y = d->X[i * p + j];
		pp += x * x;
		pc += x * y;
		cc += y * y;
		if (fabs(x) > big)
			big = fabs(x);
	}
	if (!(pp > 0.0) || !isfinite(pp) || !isfinite(cc))
		return 0;  /* a zero parent: nothing to fold into */
	const double factor = pc / pp;
	double rr = 0.0;
	for (size_t i = 0; i < d->n; i++) {
		const double e = d->X[i * p + j] - factor * d->X[i * p + l];
		rr += e * e;
	}
	double spread = 0.0;
	if (cc > 0.0) {
		if (factor == 0.0)
			return 0;
		spread = sqrt(rr / pp) / fabs(factor);
	}
	if (!(spread <= tol))
		return 0;
	/* the runs that determine the parent: those with a row where it is at
	 * least 1 % of its largest (a drift angle of 0.01 deg in a rudder run is
	 * noise, not a drift run); rows of a run are consecutive */
	size_t nruns = 0;
	int last = -1, any = 0;
	for (size_t i = 0; i < d->n; i++)
		if (fabs(d->X[i * p + l]) >= 1e-2 * big) {
			const int run = d->row ? d->row[i].run : (int)i;  /* no row record: a row each */
			nruns += !any || run != last;
			last = run;
			any = 1;
		}
	*a = (pmm_select_eta_alias){.child = j, .parent = l, .child_term = d->term[j],
				    .parent_term = d->term[l],
				    .k = d->term[j].e[PMM_F_N] - d->term[l].e[PMM_F_N],
				    .factor = factor, .spread = spread, .nruns = nruns};
	return 1;
}

/* The eligible column of term t other than j, or -1. */
static long eligible_column(const pmm_select_ctx_ *c, const pmm_term *t, size_t j)
{
	for (size_t l = 0; l < c->p; l++)
		if (l != j && c->elig[l] && pmm_term_equal(&c->d->term[l], t))
			return (long)l;
	return -1;
}

/* Folds every eta-child whose eta does not vary over its parent's rows into
 * the parent: the child leaves the candidates, the result records why. The
 * children are taken by their power of eta, lowest first, so that in a
 * chain v, vn, vnn both children go into v. The parent of child t eta^m is
 * the first eligible one of t eta^(m-1), ..., t. A forced-in child that
 * would fold is refused (PMM_EDATA), as a forced-in aliased term is. */
static int fold_eta_children(pmm_select_ctx_ *c)
{
	const pmm_design *d = c->d;
	if (d->named || !(c->o.eta_tol >= 0.0))
		return PMM_OK;
	int first = 1;
	for (int m = 1; m <= PMM_TERM_MAX_DEGREE; m++)
		for (size_t j = 0; j < c->p; j++) {
			if (d->term[j].e[PMM_F_N] != m || !c->elig[j])
				continue;
			for (int q = 1; q <= m; q++) {
				pmm_term t = d->term[j];
				t.e[PMM_F_N] = (unsigned char)(m - q);
				long l = eligible_column(c, &t, j);
				if (l < 0)
					continue;
				pmm_select_eta_alias a;
				const int folds = eta_constant(d, j, (size_t)l, c->o.eta_tol, &a);
				if (folds && c->forced[j]) {
					char text[4 * PMM_TERM_TEXT_MAX + 160];
					pmm_select_eta_alias_text(&a, d->eq, PMM_TERM_CANON, text, sizeof text);
					return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
							     "select: forced-in term %s: %s (force %s in "
							     "instead)", d->name[j], text, d->name[l]);
				}
				if (folds) {
					pmm_select_result *r = c->res;
					if (!r->eta_alias && !(r->eta_alias = calloc(c->p, sizeof *r->eta_alias)))
						return PMM_ENOMEM;
					r->eta_alias[r->n_eta_alias++] = a;
					c->elig[j] = 0;
					char what[2 * PMM_TERM_TEXT_MAX + 16];
					pmm_select_text_(what, sizeof what, "%s includes %s", d->name[l],
							 d->name[j]);
					append_note(c, first ? "; eta constant: %s" : ", %s", what);
					first = 0;
				}
				break;
			}
		}
	return PMM_OK;
}

static const char *eta_symbol(int style)
{
	return style == PMM_TERM_UTF8 ? "\u03b7" : style == PMM_TERM_MARKDOWN || style == PMM_TERM_LATEX
		       ? "\\eta" : "eta";
}

size_t pmm_select_eta_alias_text(const pmm_select_eta_alias *a, int eq, int style, char *buf,
				 size_t size)
{
	char ct[PMM_TERM_TEXT_MAX], pt[PMM_TERM_TEXT_MAX], eta[32], var[48] = "";
	const int e = style == PMM_TERM_CANON ? PMM_EQ_NONE : eq;
	const char *math = style == PMM_TERM_LATEX ? "$" : "";
	pmm_term_format(&a->child_term, e, style, ct, sizeof ct);
	pmm_term_format(&a->parent_term, e, style, pt, sizeof pt);
	const int tex = style == PMM_TERM_MARKDOWN || style == PMM_TERM_LATEX;
	if (a->k > 1)
		snprintf(eta, sizeof eta, tex ? "$%s^{%d}$" : "%s^%d", eta_symbol(style), a->k);
	else
		snprintf(eta, sizeof eta, tex ? "$%s$" : "%s", eta_symbol(style));
	if (a->spread >= 5e-5)
		snprintf(var, sizeof var, " (RMS variation %.2g %%)", 100.0 * a->spread);
	int n = snprintf(buf, size, "%s%s%s not determined: %s = %.4g%s in the %zu run%s that determine%s "
			 "%s%s%s; %s%s%s includes it", math, ct, math, eta, a->factor, var, a->nruns,
			 a->nruns == 1 ? "" : "s", a->nruns == 1 ? "s" : "", math, pt, math, math, pt, math);
	return n < 0 ? 0 : (size_t)n;
}

#define NOTE_HEAD "includes "

size_t pmm_select_eta_note(const pmm_select_result *r, size_t parent, char *buf, size_t size)
{
	size_t len = 0;
	if (size)
		buf[0] = '\0';
	for (size_t i = 0; r && i < r->n_eta_alias; i++) {
		const pmm_select_eta_alias *a = &r->eta_alias[i];
		if (a->parent != parent)
			continue;
		char ct[PMM_TERM_TEXT_MAX], pt[PMM_TERM_TEXT_MAX], pow[16] = "", var[48] = "";
		pmm_term_string(&a->child_term, ct, sizeof ct);
		pmm_term_string(&a->parent_term, pt, sizeof pt);
		if (a->k > 1)
			snprintf(pow, sizeof pow, "^%d", a->k);
		if (a->spread >= 5e-5)
			snprintf(var, sizeof var, " (RMS variation %.2g %%)", 100.0 * a->spread);
		int n = snprintf(len < size ? buf + len : NULL, len < size ? size - len : 0,
				 "%s" NOTE_HEAD "%s: eta%s = %.4g in the %zu runs that determine %s%s",
				 len ? "; " : "", ct, pow, a->factor, a->nruns, pt, var);
		if (n > 0)
			len += (size_t)n;
	}
	return len;
}

int pmm_select_eta_note_parse(const char *note, size_t which, pmm_select_eta_alias *a)
{
	if (!note || !a)
		return PMM_ENOTFOUND;
	const char *s = note;
	for (size_t w = 0;; w++) {
		if (strncmp(s, NOTE_HEAD, strlen(NOTE_HEAD)) != 0)
			return PMM_ENOTFOUND;
		const char *end = strstr(s, "; " NOTE_HEAD);
		if (w < which) {
			if (!end)
				return PMM_ENOTFOUND;
			s = end + 2;
			continue;
		}
		char term[PMM_TERM_TEXT_MAX];
		int k = 1, at = 0, at2 = 0;
		double factor, var = 0.0;
		size_t nruns;
		if (sscanf(s, NOTE_HEAD "%159[^:]: eta%n", term, &at) != 1 || at == 0)
			return PMM_ENOTFOUND;
		if (s[at] == '^' && sscanf(s + at, "^%d%n", &k, &at2) == 1)
			at += at2;
		if (sscanf(s + at, " = %lg in the %zu runs", &factor, &nruns) != 2 || k < 1)
			return PMM_ENOTFOUND;
		const char *v = strstr(s, " (RMS variation ");
		if (v && (!end || v < end))
			sscanf(v, " (RMS variation %lg", &var);
		pmm_term t;
		if (pmm_term_parse(term, &t, NULL) != PMM_OK)
			return PMM_ENOTFOUND;
		a->child = a->parent = (size_t)-1;
		a->child_term = t;
		a->k = k;
		a->factor = factor;
		a->spread = var / 100.0;
		a->nruns = nruns;
		return PMM_OK;
	}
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
	if (o->hierarchy) {
		for (size_t j = 0; j < c->p; j++)
			find_parents(c, j);
		if (close_forced(c) > 0)
			append_note(c, "%s", "; parents of forced-in terms forced in");
	}
	int status = fold_eta_children(c);
	if (status != PMM_OK)
		return status;
	ne = pmm_select_count_(c->elig, c->p);
	if (c->n <= ne)
		return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
				     "select: too few rows: %zu rows for %zu candidate terms "
				     "(the full model needs n > p)", c->n, ne);
	status = drop_aliased(c);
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
	for (size_t j = 0; j < c->p; j++) {
		c->elig[j] = !(o->force_out && o->force_out[j]);
		c->forced[j] = o->force_in && o->force_in[j];
	}
	int status = fold_eta_children(c);
	if (status != PMM_OK)
		return status;
	if (c->n <= pmm_select_count_(c->elig, c->p))
		return pmm_error_set(c->err, PMM_EDATA, NULL, 0, 0,
				     "select: too few rows: %zu rows for %zu terms", c->n,
				     pmm_select_count_(c->elig, c->p));
	status = pmm_select_push_(c, c->elig, -1, 0, NAN, NAN, "the %zu candidates as given%s",
				  pmm_select_count_(c->elig, c->p), c->start_note);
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
		pmm_select_default(&r);
	if (r.method != PMM_SELECT_SUBSETS || r.criterion == PMM_CRIT_PRESS) {
		if (out)
			*out = NULL;
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "select: the RSS-only search is all subsets by an RSS criterion");
	}
	return select_impl(d, &r, out, err, 1, 0, 1, 0);
}
