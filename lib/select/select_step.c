/* The one-term-at-a-time searches: backward elimination by t (the Esso Osaka
 * paper's procedure: from all candidates, drop the term with the smallest |t|
 * while it is below tT), and forward and bidirectional (Efroymson) stepwise
 * selection by partial F-to-enter and F-to-remove. Each move is scored on the
 * RSS workspace (accurate mode) or on the current fit's t ratios, then the new
 * model is refitted in full and recorded with the reason for the move. Ties
 * go to the lowest column index; a move back to a visited model ends the
 * search (see docs/selection.md for why that cannot happen when
 * p_enter <= p_remove). */
#include "select_private.h"

#include <gsl/gsl_cdf.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

static pmm_select_step *last_step(const pmm_select_ctx_ *c)
{
	return &c->res->step[c->res->nstep - 1];
}

/* ---- backward elimination by t ---- */

/* The droppable term with the smallest |t| (lowest index on ties), or -1. */
static long weakest_term(const pmm_select_ctx_ *c, const unsigned char *in,
			 const pmm_regress_result *f, double *tabs, double *pval)
{
	long best = -1;
	for (size_t j = 0; j < c->p; j++) {
		if (!pmm_select_removable_(c, in, j))
			continue;
		const pmm_regress_coef *co = &f->coef[pmm_select_coef_index_(in, j)];
		double t = isnan(co->t) ? 0.0 : fabs(co->t);
		if (best < 0 || t < *tabs) {
			best = (long)j;
			*tabs = t;
			*pval = co->p_value;
		}
	}
	return best;
}

/* The term with the smallest |t| below tT that only the hierarchy rule
 * keeps in (a parent of a term in the model), or -1: worth saying when the
 * search stops. */
static long held_parent(const pmm_select_ctx_ *c, const unsigned char *in,
			const pmm_regress_result *f, double *tabs)
{
	long best = -1;
	for (size_t j = 0; c->o.hierarchy && j < c->p; j++) {
		if (!in[j] || c->forced[j] || pmm_select_removable_(c, in, j))
			continue;
		double t = fabs(f->coef[pmm_select_coef_index_(in, j)].t);
		if (t < f->t_crit && (best < 0 || t < *tabs)) {
			best = (long)j;
			*tabs = t;
		}
	}
	return best;
}

static void say_held(const pmm_select_ctx_ *c, const unsigned char *in,
		     const pmm_regress_result *f)
{
	double t = 0.0;
	long h = held_parent(c, in, f, &t);
	pmm_select_result *r = c->res;
	size_t len = strlen(r->why);
	if (h >= 0)
		pmm_select_text_(r->why + len, sizeof r->why - len,
				 "; %s (|t| = %.3g) stays as a parent of a term in the model",
				 c->d->name[h], t);
}

int pmm_select_backward_(pmm_select_ctx_ *c)
{
	const pmm_design *d = c->d;
	pmm_select_result *r = c->res;
	unsigned char *in = c->tmp;
	memcpy(in, c->elig, c->p);
	int status = pmm_select_push_(c, in, -1, 0, NAN, NAN, "start: all %zu candidates%s",
				      pmm_select_count_(in, c->p), c->start_note);
	while (status == PMM_OK) {
		const pmm_select_step *cur = last_step(c);
		const pmm_regress_result *f = cur->fit;
		double tabs = 0.0, pval = NAN;
		long j = weakest_term(c, in, f, &tabs, &pval);
		if (r->nstep > c->o.max_steps) {
			pmm_select_text_(r->why, sizeof r->why, "stopped after max_steps = %zu steps",
				 c->o.max_steps);
			break;
		}
		if (j < 0) {
			pmm_select_text_(r->why, sizeof r->why,
				 "no term can be dropped: every term is forced in%s",
				 c->o.hierarchy ? " or a parent of a term in the model" : "");
			say_held(c, in, f);
			break;
		}
		if (!(tabs < f->t_crit)) {
			pmm_select_text_(r->why, sizeof r->why,
				 "every droppable term has |t| >= tT = %.3f (smallest: %s, "
				 "|t| = %.4g)", f->t_crit, d->name[j], tabs);
			say_held(c, in, f);
			break;
		}
		if (cur->k == 1) {
			pmm_select_text_(r->why, sizeof r->why,
				 "the last term %s stays although |t| = %.4g < tT = %.3f",
				 d->name[j], tabs, f->t_crit);
			break;
		}
		double tt = f->t_crit;
		in[j] = 0;
		status = pmm_select_push_(c, in, (int)j, 0, tabs, pval,
					  "removed %s: |t| = %.3g < tT = %.3f", d->name[j], tabs, tt);
	}
	r->chosen = r->nstep - 1;
	r->n_evaluated = r->nstep; /* each model's t ratios score all its moves */
	return status;
}

/* ---- forward and stepwise by partial F ---- */

/* RSS of model in with column j toggled (j < 0: as it is): from the
 * updated QR of in where the models are refitted from it, else from the
 * workspace (a QR of the compressed columns). NaN for a collinear model. */
static int rss_toggled(pmm_select_ctx_ *c, const unsigned char *in, long j, double *rss)
{
	size_t k = 0;
	for (size_t l = 0; l < c->p; l++)
		if ((in[l] != 0) != ((long)l == j))
			c->cols[k++] = l;
	c->res->n_evaluated++;
	if (pmm_select_refit_rss_(c, in, j, rss))
		return PMM_OK; /* from the updated QR of model in */
	int status = pmm_regress_ws_rss(c->ws, c->cols, k, PMM_RSS_ACCURATE, rss);
	if (status == PMM_ESINGULAR)
		*rss = NAN; /* numerically collinear: not a usable move */
	return status == PMM_ESINGULAR ? PMM_OK : status;
}

/* Partial F of one column between a smaller and a larger model:
 * ((RSS_small - RSS_large) / 1) / (RSS_large / df_large). */
static double partial_f(double rss_small, double rss_large, size_t df_large)
{
	double num = rss_small - rss_large;
	if (num < 0.0)
		num = 0.0;
	if (rss_large <= 0.0)
		return num > 0.0 ? INFINITY : 0.0;
	return num / (rss_large / (double)df_large);
}

static double f_pvalue(double f, size_t df)
{
	if (isinf(f))
		return 0.0;
	return gsl_cdf_fdist_Q(f, 1.0, (double)df);
}

typedef struct move {
	long j;       /* column, -1 for none */
	double f, p;
	size_t df;
} move;

/* The addable column with the largest F-to-enter (lowest index on ties). */
static int best_entry(pmm_select_ctx_ *c, const unsigned char *in, double rss_c, move *m)
{
	size_t k = pmm_select_count_(in, c->p);
	m->j = -1;
	if (c->n < k + 2)
		return PMM_OK; /* the larger model would have no residual df */
	m->df = c->n - k - 1;
	for (size_t j = 0; j < c->p; j++) {
		if (!pmm_select_addable_(c, in, j))
			continue;
		double rss;
		int status = rss_toggled(c, in, (long)j, &rss);
		if (status != PMM_OK)
			return status;
		if (isnan(rss))
			continue;
		double f = partial_f(rss_c, rss, m->df);
		if (m->j < 0 || f > m->f) {
			m->j = (long)j;
			m->f = f;
		}
	}
	if (m->j >= 0)
		m->p = f_pvalue(m->f, m->df);
	return PMM_OK;
}

/* The removable column with the smallest F-to-remove (lowest index on ties). */
static int worst_term(pmm_select_ctx_ *c, const unsigned char *in, double rss_c, move *m)
{
	size_t k = pmm_select_count_(in, c->p);
	m->j = -1;
	m->df = c->n - k;
	for (size_t j = 0; j < c->p; j++) {
		if (!pmm_select_removable_(c, in, j))
			continue;
		double rss;
		int status = rss_toggled(c, in, (long)j, &rss);
		if (status != PMM_OK)
			return status;
		double f = isnan(rss) ? 0.0 : partial_f(rss, rss_c, m->df);
		if (m->j < 0 || f < m->f) {
			m->j = (long)j;
			m->f = f;
		}
	}
	if (m->j >= 0)
		m->p = f_pvalue(m->f, m->df);
	return PMM_OK;
}

/* Decides the next move of the search: a removal first (stepwise only), then
 * an entry. *stop_why is set when there is none. */
static int next_move(pmm_select_ctx_ *c, const unsigned char *in, int both_ways, move *m,
		     int *adding)
{
	const pmm_design *d = c->d;
	double rss_c;
	m->j = -1;
	m->f = m->p = NAN;
	m->df = 0;
	int status = rss_toggled(c, in, -1, &rss_c);
	if (status != PMM_OK)
		return status;
	if (both_ways) {
		status = worst_term(c, in, rss_c, m);
		if (status != PMM_OK || (m->j >= 0 && m->p > c->o.p_remove)) {
			*adding = 0;
			return status;
		}
	}
	move out = *m;
	status = best_entry(c, in, rss_c, m);
	if (status != PMM_OK || (m->j >= 0 && m->p < c->o.p_enter)) {
		*adding = 1;
		return status;
	}
	pmm_select_result *r = c->res;
	if (m->j < 0)
		pmm_select_text_(r->why, sizeof r->why, "no candidate is left to enter%s",
			 both_ways && out.j >= 0 ? " and no term leaves" : "");
	else if (both_ways && out.j >= 0)
		pmm_select_text_(r->why, sizeof r->why,
			 "no term enters (best: %s, p = %.3g >= p_enter = %.3g) and none leaves "
			 "(worst: %s, p = %.3g <= p_remove = %.3g)", d->name[m->j], m->p,
			 c->o.p_enter, d->name[out.j], out.p, c->o.p_remove);
	else
		pmm_select_text_(r->why, sizeof r->why,
			 "no term enters (best: %s, F = %.4g, p = %.3g >= p_enter = %.3g)",
			 d->name[m->j], m->f, m->p, c->o.p_enter);
	m->j = -1;
	return PMM_OK;
}

static int start_model(pmm_select_ctx_ *c, unsigned char *in)
{
	for (size_t j = 0; j < c->p; j++)
		in[j] = c->forced[j] && c->elig[j];
	size_t k = pmm_select_count_(in, c->p);
	if (k == 0)
		return pmm_select_push_(c, in, -1, 0, NAN, NAN, "start: the empty model%s",
					c->start_note);
	return pmm_select_push_(c, in, -1, 0, NAN, NAN, "start: the %zu forced-in terms%s", k,
				c->start_note);
}

int pmm_select_forward_(pmm_select_ctx_ *c, int both_ways)
{
	const pmm_design *d = c->d;
	pmm_select_result *r = c->res;
	int status = c->ws ? PMM_OK : pmm_regress_ws_new(d->X, d->y, c->n, c->p, &c->ws);
	unsigned char *in = c->tmp;
	if (status == PMM_OK)
		status = start_model(c, in);
	for (size_t steps = 0; status == PMM_OK; steps++) {
		if (steps >= c->o.max_steps) {
			pmm_select_text_(r->why, sizeof r->why, "stopped after max_steps = %zu steps",
				 c->o.max_steps);
			break;
		}
		move m = {-1, NAN, NAN, 0};
		int adding = 0;
		status = next_move(c, in, both_ways, &m, &adding);
		if (status != PMM_OK || m.j < 0)
			break;
		in[m.j] = adding;
		long seen = pmm_select_visited_(r, in);
		if (seen >= 0) {
			in[m.j] = !adding;
			pmm_select_text_(r->why, sizeof r->why,
				 "stopped: %s %s (p = %.3g) would return to the model of step %ld "
				 "(a cycle)", adding ? "adding" : "removing", d->name[m.j], m.p,
				 seen);
			break;
		}
		if (adding)
			status = pmm_select_push_(c, in, (int)m.j, 1, m.f, m.p,
						  "added %s: F-to-enter = %.4g, p = %.3g < p_enter = %.3g",
						  d->name[m.j], m.f, m.p, c->o.p_enter);
		else
			status = pmm_select_push_(c, in, (int)m.j, 0, m.f, m.p,
						  "removed %s: F-to-remove = %.4g, p = %.3g > p_remove = %.3g",
						  d->name[m.j], m.f, m.p, c->o.p_remove);
	}
	if (r->nstep > 0)
		r->chosen = r->nstep - 1;
	return status;
}
