/* Replay of a free-running record: the integrator of lib/sim_integrate.c driven
 * by the recorded inputs (between two samples the rudder angle and the
 * propeller rate move linearly, as ramps whose ends are breakpoints of the
 * integration, so the right-hand side stays smooth within every step), the
 * state taken at every record time, the tested range checked as in any
 * manoeuvre; then the differences from the measured histories, over the
 * whole record and per stretch between rudder orders. */
#include <pmm/replay.h>

#include "sim_private.h"
#include "replay_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void pmm_replay_free(pmm_replay *r)
{
	if (!r)
		return;
	free(r->pred);
	pmm_sim_result_free(&r->sim);
	memset(r, 0, sizeof *r);
}

/* The propeller rate n/n0 of sample i. */
static double rate_at(const pmm_record *rec, size_t i, double U0)
{
	if (rec->ch[PMM_REC_RATE])
		return rec->ch[PMM_REC_RATE][i];
	return rec->ch[PMM_REC_PROPELLER][i] / rec->ch[PMM_REC_PROPELLER][0] * rec->ch[PMM_REC_U][0] / U0;
}

/* A ramp from a to b over [t0, t1]. */
static sim_ramp ramp(double t0, double t1, double a, double b)
{
	double rate = a == b ? INFINITY : fabs(b - a) / (t1 - t0);
	return (sim_ramp){ t0, a, b, rate };
}

static void set_initial(sim_run *R, const pmm_record *rec)
{
	const double *const *c = (const double *const *)rec->ch;
	R->t = c[PMM_REC_TIME][0];
	R->y[S_U] = c[PMM_REC_U][0];
	R->y[S_V] = c[PMM_REC_V] ? c[PMM_REC_V][0] : 0.0;
	R->y[S_R] = c[PMM_REC_R] ? c[PMM_REC_R][0] : 0.0;
	R->y[S_PSI] = c[PMM_REC_PSI] ? c[PMM_REC_PSI][0] : 0.0;
	R->y[S_X] = c[PMM_REC_X] ? c[PMM_REC_X][0] : 0.0;
	R->y[S_Y] = c[PMM_REC_Y] ? c[PMM_REC_Y][0] : 0.0;
	R->y[S_S] = 0.0;
}

static void err_add(double d, double *sum, double *sum2, double *mx, size_t *n)
{
	*sum += d;
	*sum2 += d * d;
	*mx = fmax(*mx, fabs(d));
	(*n)++;
}

/* Difference of quantity q at sample i (NaN when the record lacks it). */
static double diff(const pmm_record *rec, const pmm_sim_sample *p, size_t i, int q)
{
	const double *const *c = (const double *const *)rec->ch;
	const double deg = 180.0 / M_PI;
	switch (q) {
	case PMM_RQ_HEADING:
		return c[PMM_REC_PSI] ? (p->psi - c[PMM_REC_PSI][i]) * deg : NAN;
	case PMM_RQ_YAW_RATE:
		return c[PMM_REC_R] ? (p->r - c[PMM_REC_R][i]) * deg : NAN;
	case PMM_RQ_SPEED: {
		double v = c[PMM_REC_V] ? c[PMM_REC_V][i] : NAN;
		return c[PMM_REC_V] ? p->U - hypot(c[PMM_REC_U][i], v) : p->u - c[PMM_REC_U][i];
	}
	case PMM_RQ_DRIFT:
		return c[PMM_REC_V] ? (p->beta - atan2(-c[PMM_REC_V][i], c[PMM_REC_U][i])) * deg : NAN;
	default:
		return c[PMM_REC_X] ? hypot(p->x - c[PMM_REC_X][i], p->y - c[PMM_REC_Y][i]) : NAN;
	}
}

static void errors(const pmm_record *rec, const pmm_sim_sample *pred, size_t i0, size_t i1,
		   pmm_replay_error e[PMM_RQ_COUNT])
{
	for (int q = 0; q < PMM_RQ_COUNT; q++) {
		double s = 0, s2 = 0, mx = 0;
		size_t n = 0;
		for (size_t i = i0; i < i1; i++) {
			double d = diff(rec, &pred[i], i, q);
			if (!isnan(d))
				err_add(d, &s, &s2, &mx, &n);
		}
		e[q].rms = n ? sqrt(s2 / (double)n) : NAN;
		e[q].max = n ? mx : NAN;
		e[q].mean = n ? s / (double)n : NAN;
	}
}

/* Rudder orders: the starts of rudder movements, the rate taken over a
 * centred window of 2 s at the record's time scale (so that sensor noise
 * at high sampling rates is not a movement): moving above 0.5 deg/s (full
 * scale; model scale: times sqrt(lambda)). */
static int moving(const pmm_record *rec, size_t i, double tscale)
{
	const double *t = rec->ch[PMM_REC_TIME], *d = rec->ch[PMM_REC_RUDDER];
	double h = 1.0 / tscale;
	size_t a = i, b = i;
	while (a > 0 && t[i] - t[a] < h)
		a--;
	while (b + 1 < rec->n && t[b] - t[i] < h)
		b++;
	if (b == a)
		return 0;
	return fabs(d[b] - d[a]) / (t[b] - t[a]) > 0.5 * M_PI / 180.0 * tscale;
}

static void segments(const pmm_record *rec, pmm_replay *out, double tscale)
{
	size_t n = out->n;
	out->nseg = 0;
	size_t start = 0;
	int was = n ? moving(rec, 0, tscale) : 0;
	for (size_t i = 1; i <= n; i++) {
		int now = i < n ? moving(rec, i, tscale) : 0;
		int order = i < n && now && !was;
		if ((order || i == n) && i > start && out->nseg < PMM_REPLAY_MAX_SEGMENTS) {
			pmm_replay_segment *g = &out->seg[out->nseg++];
			g->i0 = start;
			g->i1 = i;
			g->t0 = rec->ch[PMM_REC_TIME][start];
			g->t1 = rec->ch[PMM_REC_TIME][i - 1];
			errors(rec, out->pred, g->i0, g->i1, g->err);
			start = i;
		}
		was = now;
	}
}

int pmm_replay_run(const pmm_sim_ship *s, const pmm_sim_config *cfg0,
		   const pmm_record *rec, pmm_replay *out)
{
	if (!s || !cfg0 || !rec || !out || rec->n < 2)
		return PMM_EINVAL;
	memset(out, 0, sizeof *out);
	out->pred = malloc(rec->n * sizeof *out->pred);
	if (!out->pred)
		return PMM_ENOMEM;
	pmm_sim_config cfg = *cfg0;
	cfg.full_scale = rec->full_scale;
	cfg.record_dt = 0.0;
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(s, &in);
	double lam = cfg.full_scale ? in.scale : 1.0;
	double U0 = in.U0 * sqrt(lam);
	double speed = rec->ch[PMM_REC_U][0] / U0;
	pmm_sim_result_init(&out->sim);
	out->sim.kind = PMM_SIM_STRAIGHT;
	sim_run R;
	int st = sim_run_init(&R, s, &cfg, speed, &out->sim);
	if (st)
		return sim_fail(&out->sim, st, "cannot set up the integrator");
	set_initial(&R, rec);
	const double *t = rec->ch[PMM_REC_TIME], *d = rec->ch[PMM_REC_RUDDER];
	R.eom.rudder = ramp(t[0], t[1], d[0], d[0]);
	R.eom.engine = ramp(t[0], t[1], rate_at(rec, 0, U0), rate_at(rec, 0, U0));
	sim_range_begin(&R, &in);
	sim_run_sample(&R, &out->pred[0]);
	out->n = 1;
	for (size_t i = 1; i < rec->n && !st; i++) {
		R.eom.rudder = ramp(t[i - 1], t[i], d[i - 1], d[i]);
		R.eom.engine = ramp(t[i - 1], t[i], rate_at(rec, i - 1, U0), rate_at(rec, i, U0));
		int hit;
		st = sim_run_until(&R, t[i], NULL, 0, &hit);
		if (!st) {
			R.t = t[i]; /* the breakpoint itself, not a rounding away from it */
			sim_run_sample(&R, &out->pred[out->n++]);
		}
	}
	out->sim.nrhs = R.eom.nrhs;
	sim_run_free(&R);
	out->sim.status = st;
	errors(rec, out->pred, 0, out->n, out->err);
	out->pos_end = rec->ch[PMM_REC_X] ? diff(rec, &out->pred[out->n - 1], out->n - 1, PMM_RQ_POSITION) : NAN;
	segments(rec, out, sqrt(in.scale / lam));
	if (!st)
		sim_replay_measures(rec, out);
	return st;
}
