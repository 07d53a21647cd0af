/* The plan's grids expanded into runs: for each depth, the model's matching
 * condition, and for each grid the Cartesian product of its lists, with the
 * amplitudes converted from the plan's terms (metres, degrees or prime
 * values) to the mechanism's (strut amplitude ya, yaw amplitude psia, surge
 * amplitude xa). Run ids (h11.9-A01 ...) number the runs of each mode per
 * depth in plan order, so they are stable while a plan only grows at the
 * end of a grid list. */
#include <pmm/mode.h>
#include <pmm/synth.h>

#include "grow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define G_ACCEL 9.80665
#define COND_TOL 5e-4
#define MAX_SAMPLES 1000000  /* per run: 10 channels of doubles in memory */

/* ---- conditions ---- */

static double plan_fn(const pmm_synth_plan *p)
{
	if (!isnan(p->Fn))
		return p->Fn;
	return isnan(p->speed) ? NAN : p->speed / sqrt(G_ACCEL * p->ship.lpp);
}

static void list_conditions(const pmm_model *m, char *buf, size_t size)
{
	size_t n = 0;
	buf[0] = '\0';
	for (size_t i = 0; i < pmm_model_condition_count(m) && n < size; i++) {
		const pmm_condition *c = pmm_model_condition(m, i);
		if (c->regime != PMM_REGIME_AHEAD)
			continue;
		int k = snprintf(buf + n, size - n, "%sh/T %g Fn %g", n ? ", " : "", c->h_T, c->Fn);
		n += k > 0 ? (size_t)k : 0;
	}
}

/* The ahead condition at depth h (and the plan's Fn, if known); the nearest
 * if several fit. */
static int find_condition(const pmm_model *m, const pmm_synth_plan *p, double h, size_t *index,
			  pmm_error *err)
{
	double fn = plan_fn(p), best = INFINITY;
	for (size_t i = 0; i < pmm_model_condition_count(m); i++) {
		const pmm_condition *c = pmm_model_condition(m, i);
		if (c->regime != PMM_REGIME_AHEAD || fabs(c->h_T - h) > COND_TOL * fmax(1.0, h))
			continue;
		double d = isnan(fn) ? 0 : fabs(c->Fn - fn);
		if (d <= COND_TOL && d < best) {
			best = d;
			*index = i;
		}
	}
	if (isfinite(best))
		return PMM_OK;
	char have[512];
	list_conditions(m, have, sizeof have);
	return pmm_error_set(err, PMM_ENOTFOUND, p->path[0] ? p->path : NULL, 0, 0,
			     "the model has no ahead condition at h/T %g%s%.4g (it has: %s)", h,
			     isnan(fn) ? "" : " and Fn ", isnan(fn) ? 0.0 : fn, have[0] ? have : "none");
}

/* ---- expansion ---- */

struct expansion {
	pmm_synth_planned *run;
	size_t n, cap;
	int count[PMM_MODE_COUNT]; /* runs per mode at the current depth */
};

static const pmm_synth_list *or_default(const pmm_synth_list *l, pmm_synth_list *tmp, double dflt)
{
	if (l->n > 0)
		return l;
	tmp->n = 1;
	tmp->v[0] = dflt;
	return tmp;
}

/* Converts the grid point's amplitudes to the mechanism's (ya, psia, xa). */
static void amplitudes(const pmm_synth_grid *g, const double a[3], double L, pmm_synth_motion *m)
{
	const double U = m->speed, w = m->omega;
	double ya = g->sway_kind == PMM_SYNTH_AMP_PRIME ? a[0] * U / w : a[0];
	double psia = g->yaw_kind == PMM_SYNTH_AMP_PRIME ? a[1] * U / (w * L) : a[1];
	const unsigned mo = pmm_mode_motion(g->mode);
	const int yaw_only = mo == PMM_MOTION_YAW;
	int from_yaw = yaw_only && g->yaw_kind;
	if (from_yaw)
		ya = U * tan(psia) / w;  /* the heading's peak is atan(ya w / U) */
	m->sway_amplitude = g->sway_kind || from_yaw ? ya : 0;
	m->yaw_amplitude = mo == (PMM_MOTION_SWAY | PMM_MOTION_YAW) ? psia : 0;
	m->surge_amplitude = g->surge_kind == PMM_SYNTH_AMP_PRIME ? a[2] * U / w : a[2];
	if (!g->surge_kind)
		m->surge_amplitude = 0;
}

static int push(struct expansion *e, const pmm_synth_planned *r)
{
	pmm_synth_planned *p = pmm_grow(e->run, e->n, &e->cap, sizeof *p, 64);
	if (!p)
		return PMM_ENOMEM;
	e->run = p;
	e->run[e->n++] = *r;
	return PMM_OK;
}

static size_t sample_count(const pmm_synth_plan *p, const pmm_synth_motion *m)
{
	double T = pmm_mode_is_dynamic(m->mode) ? 2 * M_PI / m->omega : 0;
	double dur = T > 0 ? (p->transient_periods + p->periods + p->tail_periods) * T
			   : p->static_duration;
	double n = T > 0 ? ceil(dur * p->rate - 1e-9) + 1 : floor(dur * p->rate + 1e-9);
	return n < MAX_SAMPLES ? (size_t)n : MAX_SAMPLES;
}

/* The astern condition at depth h: the overlay of runs with the propeller
 * reversed (eta < 0). */
static int find_astern(const pmm_model *m, const pmm_synth_plan *p, const pmm_synth_grid *g, double h,
		       const char *run, size_t *index, pmm_error *err)
{
	double best = INFINITY;
	for (size_t i = 0; i < pmm_model_condition_count(m); i++) {
		const pmm_condition *c = pmm_model_condition(m, i);
		double d = fabs(c->h_T - h);
		if (c->regime == PMM_REGIME_ASTERN && d <= COND_TOL * fmax(1.0, h) && d < best) {
			best = d;
			*index = i;
		}
	}
	if (isfinite(best))
		return PMM_OK;
	return pmm_error_set(err, PMM_ENOTFOUND, p->path[0] ? p->path : NULL, g->line, 0,
			     "run %s has eta < 0 (propeller astern), but the model has no astern condition "
			     "at h/T %g to sail it", run, h);
}

static int expand_grid(const pmm_model *model, const pmm_synth_plan *p, const pmm_synth_grid *g,
		       double h, double Fn, size_t cond, double U0, struct expansion *e, pmm_error *err)
{
	pmm_synth_list d[10];
	const pmm_synth_list *l[10] = {
		or_default(&g->speed, &d[0], isnan(p->speed) ? U0 : p->speed),
		or_default(&g->frequency, &d[1], pmm_mode_is_dynamic(g->mode) ? p->frequency : 0),
		or_default(&g->eta, &d[2], 1.0), or_default(&g->rudder, &d[3], 0.0),
		or_default(&g->drift, &d[4], 0.0), or_default(&g->sway, &d[5], 0.0),
		or_default(&g->yaw, &d[6], 0.0), or_default(&g->surge, &d[7], 0.0),
		or_default(&g->phase, &d[8], 90 * DEG), or_default(&g->turn, &d[9], 0.0)};
	size_t idx[10] = {0};
	for (;;) {
		pmm_synth_planned r;
		memset(&r, 0, sizeof r);
		pmm_synth_motion *m = &r.motion;
		m->mode = g->mode;
		m->speed = l[0]->v[idx[0]];
		m->omega = l[1]->v[idx[1]];
		m->eta = l[2]->v[idx[2]];
		m->rudder = l[3]->v[idx[3]];
		m->drift = l[4]->v[idx[4]];
		m->phase = pmm_mode_motion(g->mode) == (PMM_MOTION_SWAY | PMM_MOTION_YAW) ? l[8]->v[idx[8]] : 0;
		r.h_T = h;
		r.Fn = Fn;
		r.condition = cond;
		r.overlay = PMM_MODEL_NO_OVERLAY;
		int k = ++e->count[pmm_mode_index(g->mode)];
		snprintf(r.id, sizeof r.id, "h%g-%c%02d", h, g->mode, k);
		if (m->eta < 0) {
			/* propeller astern: the astern condition over the ahead one,
			 * at its speed unless the grid gives one */
			int st = find_astern(model, p, g, h, r.id, &r.overlay, err);
			if (st != PMM_OK)
				return st;
			const pmm_condition *a = pmm_model_condition(model, r.overlay);
			r.Fn = a->Fn;
			if (g->speed.n == 0 && isfinite(a->speed.value))
				m->speed = a->speed.value;
		}
		/* a rotating arm: r, or U over the arm's radius */
		m->yaw_rate = g->turn_kind == PMM_SYNTH_TURN_RADIUS ? m->speed / l[9]->v[idx[9]] : l[9]->v[idx[9]];
		if (pmm_mode_is_dynamic(g->mode)) {
			double a[3] = {l[5]->v[idx[5]], l[6]->v[idx[6]], l[7]->v[idx[7]]};
			amplitudes(g, a, p->ship.lpp, m);
			m->ramp = p->transient_periods * 2 * M_PI / m->omega;
		}
		r.nsamples = sample_count(p, m);
		if (push(e, &r) != PMM_OK)
			return PMM_ENOMEM;
		int j = 9;  /* odometer: the last list turns fastest */
		while (j >= 0 && ++idx[j] == l[j]->n)
			idx[j--] = 0;
		if (j < 0)
			return PMM_OK;
	}
}

int pmm_synth_expand(const pmm_model *model, const pmm_synth_plan *p, pmm_synth_planned **out,
		     size_t *n, pmm_error *err)
{
	if (!model || !p || !out || !n)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	*n = 0;
	int st = pmm_synth_plan_check(p, err);
	if (st != PMM_OK)
		return st;
	pmm_synth_list depths = p->depths;
	if (p->all_depths) {
		depths.n = 0;
		for (size_t i = 0; i < pmm_model_condition_count(model) && depths.n < PMM_SYNTH_LIST_MAX; i++)
			if (pmm_model_condition(model, i)->regime == PMM_REGIME_AHEAD)
				depths.v[depths.n++] = pmm_model_condition(model, i)->h_T;
	}
	struct expansion e = {0};
	for (size_t k = 0; st == PMM_OK && k < depths.n; k++) {
		size_t ci = 0;
		st = find_condition(model, p, depths.v[k], &ci, err);
		if (st != PMM_OK)
			break;
		const pmm_condition *c = pmm_model_condition(model, ci);
		double U0 = isfinite(c->speed.value) ? c->speed.value : p->speed;
		if (!(U0 > 0)) {
			st = pmm_error_set(err, PMM_EDATA, p->path[0] ? p->path : NULL, 0, 0,
					   "condition h/T %g Fn %g has no U0 and the plan no speed", c->h_T,
					   c->Fn);
			break;
		}
		memset(e.count, 0, sizeof e.count);
		for (size_t i = 0; st == PMM_OK && i < p->ngrid; i++)
			st = expand_grid(model, p, &p->grid[i], c->h_T, c->Fn, ci, U0, &e, err);
		if (st == PMM_ENOMEM)
			pmm_error_set(err, st, NULL, 0, 0, "out of memory");
	}
	for (size_t i = 0; st == PMM_OK && i < e.n; i++)
		if (e.run[i].nsamples >= MAX_SAMPLES)
			st = pmm_error_set(err, PMM_EDATA, p->path[0] ? p->path : NULL, 0, 0,
					   "run %s would have %d or more samples", e.run[i].id, MAX_SAMPLES);
	if (st != PMM_OK) {
		free(e.run);
		return st;
	}
	*out = e.run;
	*n = e.n;
	return PMM_OK;
}
