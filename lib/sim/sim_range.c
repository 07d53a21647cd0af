/* The tested range during a simulation: after every integration step the
 * state (eta, v', r', delta, drift angle, u') is compared with the range of
 * the data that fitted the model (pmm/model.h), and the first crossing of
 * each quantity is located, to the integrator's accuracy, by regula falsi on
 * exact re-steps from the start of the step (the run itself is not moved:
 * a run that leaves the range integrates exactly as one that does not). One
 * warning per quantity and run; every measure taken later is marked. */
#include "sim_private.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double q_value(const sim_eom *e, int q, double t, const double y[])
{
	pmm_state s;
	sim_eom_prime(e, t, y, &s);
	switch (q) {
	case PMM_RANGE_ETA: return s.n;
	case PMM_RANGE_V: return s.v;
	case PMM_RANGE_R: return s.r;
	case PMM_RANGE_DELTA: return s.d;
	case PMM_RANGE_BETA: return atan2(-y[S_V], y[S_U]);
	default: return s.u;
	}
}

/* The range that applies to quantity q at value x: the astern overlay's
 * for eta < 0 when it records one. NULL when nothing is recorded. */
static const pmm_range *range_for(const pmm_sim_ship_info *in, int q, double x)
{
	const pmm_range *g = &in->range[q];
	if (q == PMM_RANGE_ETA && x < 0.0 && in->has_astern && !isnan(in->astern_eta.lo))
		g = &in->astern_eta;
	return isnan(g->lo) || isnan(g->hi) ? NULL : g;
}

static pmm_sim_range_warning *find_warning(pmm_sim_result *res, int q)
{
	for (size_t i = 0; i < res->nrange_warn; i++)
		if (res->range_warn[i].quantity == q)
			return &res->range_warn[i];
	return NULL;
}

static double beyond(const pmm_sim_range_warning *w, double x)
{
	return x > w->hi ? x - w->hi : x < w->lo ? w->lo - x : 0.0;
}

static void add_warning(pmm_sim_result *res, int q, const pmm_range *g, double t, double heading,
			double value, double x)
{
	pmm_sim_range_warning *w = &res->range_warn[res->nrange_warn++];
	*w = (pmm_sim_range_warning){ q, g->lo, g->hi, t, heading, value, x };
}

typedef struct crossing {
	int q;
	double level;
} crossing;

static double q_g(sim_run *R, const void *ctx, double t, const double *y)
{
	const crossing *c = ctx;
	return q_value(&R->eom, c->q, t, y) - c->level;
}

/* The time in (0, H] at which quantity q crosses level on the step from
 * (t0, y0), and the heading there. */
static void locate_crossing(sim_run *R, int q, double t0, const double *y0, double H, double level,
			    double *t, double *psi)
{
	crossing c = { q, level };
	double ybest[S_DIM], off;
	double g0 = q_g(R, &c, t0, y0), g1 = q_g(R, &c, t0 + H, R->y);
	if (sim_run_falsi(R, q_g, &c, t0, y0, H, g0, g1, 1e-12 * fmax(fabs(level), 1e-3), &off, ybest))
		memcpy(ybest, R->y, sizeof ybest); /* a re-step failed: the step's end */
	*t = t0 + off;
	*psi = ybest[S_PSI];
}

void sim_range_begin(sim_run *R, const pmm_sim_ship_info *in)
{
	R->range_info = in;
	R->res->range_checked = in->has_range;
	if (!in->has_range)
		return;
	for (int q = 0; q < PMM_RANGE_COUNT; q++) {
		double x = q_value(&R->eom, q, R->t, R->y);
		const pmm_range *g = range_for(in, q, x);
		if (g && (x < g->lo || x > g->hi))
			add_warning(R->res, q, g, R->t, R->y[S_PSI] / SIM_DEG, x, x);
	}
}

void sim_range_step(sim_run *R, double t0, const double *y0)
{
	const pmm_sim_ship_info *in = R->range_info;
	if (!in || !in->has_range)
		return;
	pmm_sim_result *res = R->res;
	for (int q = 0; q < PMM_RANGE_COUNT; q++) {
		double x = q_value(&R->eom, q, R->t, R->y);
		pmm_sim_range_warning *w = find_warning(res, q);
		if (w) {
			if (beyond(w, x) > beyond(w, w->extreme))
				w->extreme = x;
			continue;
		}
		const pmm_range *g = range_for(in, q, x);
		if (!g || (x >= g->lo && x <= g->hi))
			continue;
		double level = x > g->hi ? g->hi : g->lo, t, psi;
		double x0 = q_value(&R->eom, q, t0, y0);
		if ((x > g->hi && x0 <= g->hi) || (x < g->lo && x0 >= g->lo)) {
			locate_crossing(R, q, t0, y0, R->t - t0, level, &t, &psi);
		} else { /* a jump (an order taking effect at once): at the step's start */
			t = t0;
			psi = y0[S_PSI];
			level = x0;
		}
		add_warning(res, q, g, t, psi / SIM_DEG, level, x);
	}
}

void sim_range_point(pmm_sim_result *res, const pmm_sim_ship_info *in, const pmm_state *s,
		     double beta, int *outside)
{
	*outside = 0;
	res->range_checked = in->has_range;
	if (!in->has_range)
		return;
	const double x[PMM_RANGE_COUNT] = { s->n, s->v, s->r, s->d, beta, s->u };
	for (int q = 0; q < PMM_RANGE_COUNT; q++) {
		const pmm_range *g = range_for(in, q, x[q]);
		if (!g || (x[q] >= g->lo && x[q] <= g->hi))
			continue;
		*outside = 1;
		pmm_sim_range_warning *w = find_warning(res, q);
		if (!w)
			add_warning(res, q, g, NAN, NAN, x[q], x[q]);
		else if (beyond(w, x[q]) > beyond(w, w->extreme))
			w->extreme = x[q];
	}
}

char *pmm_sim_range_describe(const pmm_sim_range_warning *w, char *buf, size_t size)
{
	int ang = w->quantity == PMM_RANGE_DELTA || w->quantity == PMM_RANGE_BETA;
	double k = ang ? 1.0 / SIM_DEG : 1.0;
	const char *u = ang ? " deg" : "";
	static const char *const label[PMM_RANGE_COUNT] = { "eta", "v'", "r'", "delta", "drift angle", "u'" };
	const char *name = w->quantity >= 0 && w->quantity < PMM_RANGE_COUNT ? label[w->quantity] : "?";
	if (isnan(w->t))
		snprintf(buf, size, "%s left the tested range [%.4g, %.4g]%s: %.4g at the first steady state outside, "
			 "%.4g at most", name, w->lo * k, w->hi * k, u, w->value * k, w->extreme * k);
	else
		snprintf(buf, size, "%s left the tested range [%.4g, %.4g]%s at t = %.5g s, heading change %.4g deg "
			 "(%.4g there, %.4g at most)", name, w->lo * k, w->hi * k, u, w->t, w->heading,
			 w->value * k, w->extreme * k);
	return buf;
}
