/* The test conditions of a campaign as its reader forms them
 * (include/pmm/campaign.h, docs/campaign-format.md "Test conditions"): the
 * named conditions checked, every run put in one (named, or grouped by depth
 * and nominal speed within group_tolerance), each condition keyed by its
 * depth to 0.01 and the Froude number of U0 to 1e-4; and the lookups of a
 * condition by its key. The rules on analysed runs (the speed check, eta,
 * the key of a result) are lib/condition.c's. */
#include "campaign_conditions.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define G_ACCEL 9.80665

void pmm_campaign_conditions_default(pmm_condition_opts *o)
{
	o->speed_tolerance = PMM_CONDITION_SPEED_TOLERANCE;
	o->group_tolerance = PMM_CONDITION_GROUP_TOLERANCE;
}

double pmm_condition_key_depth(double h_T)
{
	return round(h_T * 100) / 100;
}

double pmm_condition_key_froude(double U, double lpp)
{
	const double fn = U / sqrt(G_ACCEL * lpp);
	return fn < 1e300 ? round(fn * 1e4) / 1e4 : fn;  /* a speed of 1e308 m/s stays finite */
}

int pmm_condition_same_depth(double a, double b)
{
	return fabs(a - b) < 0.005;
}

int pmm_condition_near_speed(double U, double U0, double tol)
{
	return fabs(U / U0 - 1.0) <= tol;
}

static int check_named(const pmm_campaign *c, const pmm_test_condition *k, pmm_error *err)
{
	const char *why = !(k->h_T > 1.0) ? "needs h_T > 1 (water depth / draught)"
			  : !(k->speed > 0) ? "needs a positive speed (U0, the reference speed)"
			  : !isnan(k->propeller_rate) && !(k->propeller_rate > 0)
				  ? "needs a positive propeller_rate (n0, rps)"
			  : k->pool && isnan(k->propeller_rate)
				  ? "has pool = yes and needs propeller_rate (n0, the rate at U0): the runs at "
				    "other speeds enter through eta = (n/n0)(U0/U)"
				  : NULL;
	if (why)
		return pmm_error_set(err, PMM_EDATA, c->path, k->line, 0, "[condition %s] %s", k->name, why);
	return PMM_OK;
}

/* The named condition a run's `condition` key names; sets r->cond. */
static int join_named(pmm_campaign *c, size_t nnamed, pmm_run *r, pmm_error *err)
{
	size_t k = 0;
	while (k < nnamed && strcmp(c->cond[k].name, r->condition))
		k++;
	if (k == nnamed) {
		char list[512] = "";
		size_t len = 0;
		for (size_t j = 0; j < nnamed && len < sizeof list - 1; j++)
			len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", j ? ", " : "", c->cond[j].name);
		return pmm_error_set(err, PMM_EDATA, r->source, r->line, 0,
				     "run '%s': unknown condition '%s' (the campaign's [condition NAME] sections: "
				     "%s)", r->id, r->condition, nnamed ? list : "none");
	}
	pmm_test_condition *t = &c->cond[k];
	const double tol = c->conditions.group_tolerance;
	if (isnan(r->h_T))
		r->h_T = t->h_T;
	else if (!pmm_condition_same_depth(r->h_T, t->h_T))
		return pmm_error_set(err, PMM_EDATA, r->source, r->line, 0,
				     "run '%s': h_T %g, but its condition '%s' has h_T %g", r->id, r->h_T, t->name,
				     t->h_T);
	if (isnan(r->speed))
		r->speed = t->speed;
	else if (r->speed > 0 && !pmm_condition_near_speed(r->speed, t->speed, tol) && !t->pool)
		return pmm_error_set(err, PMM_EDATA, r->source, r->line, 0,
				     "run '%s': nominal speed %g m/s, but its condition '%s' has U0 = %g m/s "
				     "(group_tolerance %g %%): give the run its own condition, or set pool = yes "
				     "and propeller_rate in [condition %s] to take it in through eta = "
				     "(n/n0)(U0/U)", r->id, r->speed, t->name, t->speed, 100 * tol, t->name);
	if (r->eta_given && !isnan(r->propeller_rate) && !isnan(t->propeller_rate))
		return pmm_error_set(err, PMM_EDATA, r->source, r->line, 0,
				     "run '%s' gives both eta and propeller_rate in condition '%s' (n0 %g rps), "
				     "whose eta is (n/n0)(U0/U): give one", r->id, t->name, t->propeller_rate);
	r->cond = k;
	return PMM_OK;
}

struct member {
	size_t run;
	double depth, speed;
};

static int cmp_member(const void *a, const void *b)
{
	const struct member *x = a, *y = b;
	if (x->depth != y->depth)
		return (x->depth > y->depth) - (x->depth < y->depth);
	if (x->speed != y->speed)
		return (x->speed > y->speed) - (x->speed < y->speed);
	return (x->run > y->run) - (x->run < y->run);
}

/* The runs without a condition grouped by depth (to 0.01) and nominal
 * speed: sorted by speed, a group takes every run within group_tolerance of
 * its slowest, so the result does not depend on the order of the runs. The
 * groups become conditions in the order of their first run. */
static int group_runs(pmm_campaign *c, size_t nnamed, pmm_error *err)
{
	const size_t none = (size_t)-1;
	struct member *m = malloc((c->nrun ? c->nrun : 1) * sizeof *m);
	size_t *group = malloc((c->nrun ? c->nrun : 1) * sizeof *group);
	if (!m || !group) {
		free(m);
		free(group);
		return pmm_error_set(err, PMM_ENOMEM, c->path, 0, 0, "out of memory");
	}
	size_t nm = 0, ng = 0;
	for (size_t i = 0; i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		group[i] = none;
		if (r->cond == none && r->h_T > 1.0 && r->speed > 0 && isfinite(r->speed))
			m[nm++] = (struct member){i, pmm_condition_key_depth(r->h_T), r->speed};
	}
	qsort(m, nm, sizeof *m, cmp_member);
	for (size_t a = 0; a < nm;) {
		size_t b = a;
		while (b < nm && m[b].depth == m[a].depth && m[b].speed <= m[a].speed * (1 + c->conditions.group_tolerance))
			group[m[b++].run] = ng;
		ng++;
		a = b;
	}
	free(m);
	/* number the groups by their first run */
	size_t *order = malloc((ng ? ng : 1) * sizeof *order);
	pmm_test_condition *cond = realloc(c->cond, (nnamed + ng ? nnamed + ng : 1) * sizeof *cond);
	if (!order || !cond) {
		free(order);
		free(group);
		if (cond)
			c->cond = cond;
		return pmm_error_set(err, PMM_ENOMEM, c->path, 0, 0, "out of memory");
	}
	c->cond = cond;
	for (size_t g = 0; g < ng; g++)
		order[g] = none;
	size_t next = nnamed;
	for (size_t i = 0; i < c->nrun; i++) {
		if (group[i] == none)
			continue;
		if (order[group[i]] == none) {
			order[group[i]] = next;
			cond[next] = (pmm_test_condition){.h_T = pmm_condition_key_depth(c->run[i].h_T), .propeller_rate = NAN};
			next++;
		}
		/* the mean nominal speed, as a running mean (no sum to overflow) */
		pmm_test_condition *t = &cond[order[group[i]]];
		t->nrun++;
		t->speed += (c->run[i].speed - t->speed) / (double)t->nrun;
		c->run[i].cond = order[group[i]];
	}
	c->ncond = next;
	for (size_t k = nnamed; k < next; k++)
		cond[k].nrun = 0;  /* counted again below with the named ones */
	free(order);
	free(group);
	return PMM_OK;
}

int pmm_campaign_conditions_form(pmm_campaign *c, pmm_error *err)
{
	if (!c)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	const size_t nnamed = c->ncond, none = (size_t)-1;
	const double tol = c->conditions.group_tolerance;
	for (size_t k = 0; k < nnamed; k++) {
		int st = check_named(c, &c->cond[k], err);
		if (st != PMM_OK)
			return st;
	}
	for (size_t i = 0; i < c->nrun; i++) {
		pmm_run *r = &c->run[i];
		r->cond = none;
		if (r->condition[0]) {
			int st = join_named(c, nnamed, r, err);
			if (st != PMM_OK)
				return st;
			continue;
		}
		/* a run that names no condition joins a declared one of its depth and speed */
		for (size_t k = 0; k < nnamed && r->cond == none; k++)
			if (r->h_T > 1.0 && pmm_condition_same_depth(r->h_T, c->cond[k].h_T) && r->speed > 0 &&
			    pmm_condition_near_speed(r->speed, c->cond[k].speed, tol))
				r->cond = k;
	}
	int st = group_runs(c, nnamed, err);
	if (st != PMM_OK)
		return st;
	for (size_t i = 0; i < c->nrun; i++)
		if (c->run[i].cond != none)
			c->cond[c->run[i].cond].nrun++;
	for (size_t k = 0; k < c->ncond; k++) {
		pmm_test_condition *t = &c->cond[k];
		t->Fn = pmm_condition_key_froude(t->speed, c->ship.lpp);
		for (size_t j = 0; j < k; j++)
			if (pmm_condition_same_depth(pmm_condition_key_depth(t->h_T), pmm_condition_key_depth(c->cond[j].h_T)) && c->cond[j].Fn == t->Fn) {
				char a[160], b[160];
				pmm_campaign_condition_label(c, pmm_condition_key_depth(t->h_T), t->Fn, a, sizeof a);
				snprintf(b, sizeof b, "%s", c->cond[j].name[0] ? c->cond[j].name : "a group of runs");
				return pmm_error_set(err, PMM_EDATA, c->path, t->line, 0,
						     "conditions '%s' and '%s' have one key (h/T %g, Fn %.4f): "
						     "give them depths or speeds that differ, or merge them",
						     t->name[0] ? t->name : a, b, pmm_condition_key_depth(t->h_T), t->Fn);
			}
	}
	return PMM_OK;
}

const pmm_test_condition *pmm_campaign_condition_find(const pmm_campaign *c, double h_T, double fn)
{
	for (size_t k = 0; c && k < c->ncond; k++)
		if (pmm_condition_same_depth(pmm_condition_key_depth(c->cond[k].h_T), h_T) && fabs(c->cond[k].Fn - fn) < 5e-5)
			return &c->cond[k];
	return NULL;
}

char *pmm_campaign_condition_label(const pmm_campaign *c, double h_T, double fn, char *buf, size_t size)
{
	const pmm_test_condition *t = pmm_campaign_condition_find(c, h_T, fn);
	if (t && t->name[0])
		snprintf(buf, size, "%s (h/T %g, Fn %.4f)", t->name, h_T, fn);
	else
		snprintf(buf, size, "h/T %g Fn %.4f", h_T, fn);
	return buf;
}

