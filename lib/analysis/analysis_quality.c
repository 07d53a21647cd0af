/* The checks of a run's channels against its mode and against themselves
 * (lib/analysis_quality.h; the rules and thresholds are in docs/harmonics.md,
 * "Runs that contradict their mode" and "Broken channels").
 *
 * A contradiction of the mode is an error: the runs list says one test and
 * the log shows another, and the fit of the declared mode would drop what
 * the log carries (a rudder angle, a yaw rate) without a word. The fix is in
 * the runs list. A broken channel is a flag: the run is reported with the
 * channel and the values, and the fits leave it out. */
#include "analysis_quality.h"

#include <pmm/mode.h>
#include <pmm/term.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

/* Steady runs: a mean rudder angle or drift angle beyond this is not zero. */
#define STEADY_ANGLE_TOL (0.5 * DEG)
/* Steady runs: a mean or oscillating yaw rate beyond this r' = r L / U, an
 * oscillating sway velocity beyond this v' = v / U. */
#define STEADY_RATE_TOL 0.02
/* Steady runs: the mode predicts a side force and a yaw moment beyond this
 * drift or rudder angle. */
#define PREDICT_ANGLE (1.0 * DEG)

double pmm_nth_smallest(double *x, size_t n, size_t k)
{
	size_t lo = 0, hi = n - 1;
	while (lo < hi) {
		double pivot = x[lo + (hi - lo) / 2];
		size_t i = lo, j = hi;
		while (i <= j) {
			while (x[i] < pivot)
				i++;
			while (x[j] > pivot)
				j--;
			if (i <= j) {
				double t = x[i];
				x[i] = x[j];
				x[j] = t;
				i++;
				if (j == 0)
					break;
				j--;
			}
		}
		if (k <= j)
			hi = j;
		else if (k >= i)
			lo = i;
		else
			return x[k];
	}
	return x[k];
}

struct pmm_stats pmm_window_stats(const double *t, const double *x, size_t i0, size_t i1)
{
	struct pmm_stats st = {0, 0, 0, 0, 0, 0};
	size_t n = i1 - i0;
	double tm = 0, xm = 0;
	for (size_t i = i0; i < i1; i++) {
		tm += t[i];
		xm += x[i];
	}
	tm /= n;
	xm /= n;
	double stt = 0, stx = 0, sxx = 0;
	for (size_t i = i0; i < i1; i++) {
		double dt = t[i] - tm, dx = x[i] - xm;
		stt += dt * dt;
		stx += dt * dx;
		sxx += dx * dx;
	}
	st.mean = xm;
	st.t_mean = tm;
	st.sd = n > 1 ? sqrt(sxx / (n - 1)) : 0;
	double dur = t[i1 - 1] - t[i0];
	st.slope = stt > 0 ? stx / stt : 0;
	st.trend = stt > 0 ? stx / stt * dur : 0;
	/* the standard error of that change, from the scatter about the line */
	double rss = stt > 0 ? sxx - stx * stx / stt : sxx;
	st.se_trend = (stt > 0 && n > 2) ? sqrt(fmax(rss, 0) / (n - 2) / stt) * dur : 0;
	return st;
}

/* ---- the spike test ---- */

/* The resolution of a channel: its smallest non-zero step between
 * consecutive samples, when it has at least 8 of them. A channel that sits
 * on one value but for a few jumps has no resolution to speak of (0): any
 * jump of it is an outlier. */
static double resolution(const double *x, size_t n)
{
	double q = INFINITY;
	size_t steps = 0;
	for (size_t i = 1; i < n; i++) {
		double d = fabs(x[i] - x[i - 1]);
		if (d > 0) {
			steps++;
			if (d < q)
				q = d;
		}
	}
	return steps >= 8 && isfinite(q) ? q : 0;
}

int pmm_quality_spike(const double *x, const double *e, size_t n, pmm_spike *out)
{
	memset(out, 0, sizeof *out);
	if (n < 8)
		return PMM_OK;
	/* a sample so large that the residuals overflow: the largest is the spike */
	for (size_t i = 0; i < n; i++)
		if (!isfinite(e[i])) {
			for (size_t j = 0; j < n; j++)
				if (!(fabs(x[j]) <= fabs(x[out->at])))
					out->at = j;
			out->dev = INFINITY;
			out->found = 1;
			return PMM_OK;
		}
	double *w = malloc(n * sizeof *w);
	if (!w)
		return PMM_ENOMEM;
	memcpy(w, e, n * sizeof *w);
	double med = pmm_nth_smallest(w, n, n / 2);
	double big = 0;
	for (size_t i = 0; i < n; i++) {
		w[i] = fabs(e[i] - med);
		big = fmax(big, fabs(x[i]));
	}
	double mad = pmm_nth_smallest(w, n, n / 2);
	free(w);
	/* the floors: the channel's resolution (a quantised channel whose noise
	 * is below one step has a MAD of 0) and the rounding of the arithmetic */
	double scale = fmax(1.4826 * mad, fmax(resolution(x, n), 1e-9 * big));
	for (size_t i = 0; i < n; i++) {
		double d = fabs(e[i] - med);
		if (d > out->dev) {
			out->dev = d;
			out->at = i;
		}
	}
	out->scale = scale;
	out->found = out->dev > PMM_SPIKE_LIMIT * scale;
	return PMM_OK;
}

/* ---- the reasons, for people ---- */

static void say(pmm_run_result *res, const char *fmt, ...)
{
	size_t k = strlen(res->quality);
	if (k + 4 >= sizeof res->quality)
		return;
	if (k) {
		memcpy(res->quality + k, "; ", 3);
		k += 2;
	}
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(res->quality + k, sizeof res->quality - k, fmt, ap);
	va_end(ap);
}

/* ---- what the mode identifies and predicts ---- */

/* Whether mode identifies a term with factor f (or |f|) in any equation. */
static int mode_identifies(int mode, int f)
{
	const pmm_mode_desc *d = pmm_mode_find(mode);
	if (!d)
		return 0;
	const char *lists[2] = {d->terms_x, d->terms_yn};
	for (int l = 0; l < 2; l++) {
		const char *p = lists[l];
		while (p && *p) {
			while (*p == ' ')
				p++;
			size_t len = strcspn(p, " ");
			char word[PMM_TERM_TEXT_MAX];
			if (len > 0 && len < sizeof word) {
				memcpy(word, p, len);
				word[len] = '\0';
				pmm_term t;
				if (pmm_term_parse(word, &t, NULL) == PMM_OK && (t.e[f] || t.e[f + 1]))
					return 1;
			}
			p += len;
		}
	}
	return 0;
}

/* ---- contradictions of the mode ---- */

static int contradiction(const pmm_run *r, pmm_error *err, const char *fmt, ...)
{
	char what[384];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	return pmm_error_set(err, PMM_EDATA, r->file, 0, 0, "run '%s' is declared mode %c (%s) but %s",
			     r->id, r->mode, pmm_mode_name(r->mode), what);
}

int pmm_quality_nominal(const pmm_run *r, pmm_error *err)
{
	if (pmm_mode_is_dynamic(r->mode))
		return PMM_OK;
	if (fabs(r->rudder) > STEADY_ANGLE_TOL && !mode_identifies(r->mode, PMM_F_D))
		return contradiction(r, err,
				     "the runs list gives it a rudder angle of %.4g deg: its fit has no "
				     "rudder term and would ignore it (a static drift and rudder run is "
				     "mode G; a static drift run has rudder 0)", r->rudder / DEG);
	if (fabs(r->drift) > STEADY_ANGLE_TOL && !mode_identifies(r->mode, PMM_F_V))
		return contradiction(r, err,
				     "the runs list gives it a drift angle of %.4g deg: its fit has no "
				     "drift term and would ignore it (a static drift and rudder run is "
				     "mode G; a static rudder run has drift 0)", r->drift / DEG);
	return PMM_OK;
}

/* The mean of channel id as logged: the perturbation's gain and offset off. */
static double logged(double mean, int id, const pmm_run_perturbation *p)
{
	return p ? (mean - p->offset[id]) / (1 + p->gain[id]) : mean;
}

int pmm_quality_steady_mode(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
			    const struct columns *cols, size_t i0, size_t i1, double U,
			    const pmm_run_perturbation *p, pmm_error *err)
{
	const pmm_analysis_opts *a = &c->analysis;
	const double *ch[PMM_CH_COUNT];
	for (int id = 0; id < PMM_CH_COUNT; id++)
		ch[id] = cols->idx[id] >= 0 ? s->col[cols->idx[id]] : NULL;
	const double L = c->ship.lpp, *t = ch[PMM_CH_TIME];
	/* the motions a PMM imposes: a static run must not show them */
	if (ch[PMM_CH_SWAY]) {
		const double *y = ch[PMM_CH_SWAY];
		double amp = pmm_window_stats(t, y, i0, i1).sd * M_SQRT2;
		if (amp > a->static_sway_tol)
			return contradiction(r, err, "its sway position moves (amplitude about %.4g m > "
					     "static_sway_tolerance %.4g m)", amp, a->static_sway_tol);
	}
	if (ch[PMM_CH_YAW]) {
		const double *psi = ch[PMM_CH_YAW];
		double amp = pmm_window_stats(t, psi, i0, i1).sd * M_SQRT2;
		if (amp > a->static_yaw_tol)
			return contradiction(r, err, "its yaw angle oscillates (amplitude about %.3g deg > "
					     "static_yaw_tolerance %.3g deg)", amp / DEG, a->static_yaw_tol / DEG);
	}
	if (ch[PMM_CH_SWAY_VEL] && U > 0) {
		const double *v = ch[PMM_CH_SWAY_VEL];
		double amp = pmm_window_stats(t, v, i0, i1).sd * M_SQRT2;
		if (amp / U > STEADY_RATE_TOL)
			return contradiction(r, err, "its logged sway velocity oscillates (amplitude "
					     "about %.4g m/s, v' %.4g > %g)", amp, amp / U,
					     STEADY_RATE_TOL);
	}
	if (ch[PMM_CH_YAW_RATE] && U > 0 && !mode_identifies(r->mode, PMM_F_R)) {
		const double *yr = ch[PMM_CH_YAW_RATE];
		struct pmm_stats sr = pmm_window_stats(t, yr, i0, i1);
		double mean = logged(sr.mean, PMM_CH_YAW_RATE, p), amp = sr.sd * M_SQRT2;
		if (fabs(mean) * L / U > STEADY_RATE_TOL)
			return contradiction(r, err, "its logged yaw rate is %.4g deg/s on average "
					     "(r' = r L/U = %.4g, more than %g): its fit has no yaw-rate term "
					     "and would ignore it (a steady run at a yaw rate, on a rotating "
					     "arm, is mode H)", mean / DEG, mean * L / U,
					     STEADY_RATE_TOL);
		if (amp * L / U > STEADY_RATE_TOL)
			return contradiction(r, err, "its logged yaw rate oscillates (amplitude about "
					     "%.4g deg/s, r' %.4g > %g)", amp / DEG,
					     amp * L / U, STEADY_RATE_TOL);
	}
	/* an angle the mode's fit has no term for: the rudder, the drift (yaw) */
	static const struct {
		int ch, factor;
		const char *what, *after, *term;
	} angles[] = {{PMM_CH_RUDDER, PMM_F_D, "rudder angle is", " on average", "rudder"},
		      {PMM_CH_YAW, PMM_F_V, "yaw angle gives a drift angle of", "", "drift"}};
	for (size_t k = 0; k < sizeof angles / sizeof angles[0]; k++) {
		const int id = angles[k].ch;
		if (!ch[id] || mode_identifies(r->mode, angles[k].factor))
			continue;
		double angle = logged(pmm_window_stats(t, ch[id], i0, i1).mean, id, p);
		if (fabs(angle) > STEADY_ANGLE_TOL)
			return contradiction(r, err, "its logged %s %.4g deg%s (more than %g deg): its fit has no %s "
					     "term and would ignore it (a static drift and rudder run is mode G)",
					     angles[k].what, angle / DEG, angles[k].after, STEADY_ANGLE_TOL / DEG,
					     angles[k].term);
	}
	return PMM_OK;
}

/* ---- broken channels ---- */

/* Whether the mode predicts force k (0 X, 1 Y, 2 N) in this run, and
 * whether it predicts an oscillation of it. Y and N oscillate in sway and
 * yaw; in a steady run they are predicted beyond a drift or rudder angle of
 * 1 deg; in surge they vanish by symmetry. X oscillates in surge; elsewhere
 * it may well be 0 throughout (at the self-propulsion point, eta = 1, the
 * thrust balances the resistance), so it is not judged. */
static void prediction(const pmm_run *r, const pmm_run_result *res, int k, int *force, int *osc)
{
	const unsigned mo = pmm_mode_motion(r->mode);
	if (k == 0)
		*force = *osc = (mo & PMM_MOTION_SURGE) != 0;
	else if (pmm_mode_is_dynamic(r->mode))
		*force = *osc = (mo & (PMM_MOTION_SWAY | PMM_MOTION_YAW)) != 0;
	else {
		*force = fabs(res->beta) > PREDICT_ANGLE || fabs(res->delta) > PREDICT_ANGLE;
		*osc = 0;
	}
}

static const char *unit_of(int k)
{
	return k == 2 ? "N*m" : "N";
}

/* A dead channel (0 throughout where the mode predicts a force) or a
 * frozen one (one value throughout where the mode predicts an
 * oscillation). A steady channel held at one value is not judged: a
 * noise-free simulated log is that too. */
static void dead_channels(const pmm_run *r, const double *F[3], size_t i0, size_t i1,
			  pmm_run_result *res)
{
	for (int k = 0; k < 3; k++) {
		int force, osc;
		prediction(r, res, k, &force, &osc);
		if (!F[k] || !force)
			continue;
		int constant = 1;
		for (size_t i = i0 + 1; i < i1 && constant; i++)
			constant = F[k][i] == F[k][i0];
		if (!constant)
			continue;
		if (F[k][i0] == 0) {
			res->flags |= PMM_FLAG_DEAD;
			say(res, "%c is 0 in all %zu samples of the window where the mode predicts a %s "
				 "(a dead dynamometer channel?)", "XYN"[k], i1 - i0, k == 2 ? "moment" : "force");
		} else if (osc) {
			res->flags |= PMM_FLAG_DEAD;
			say(res, "%c is %.6g %s in all %zu samples of the window where the mode predicts an "
				 "oscillation (a frozen channel?)", "XYN"[k], F[k][i0], unit_of(k), i1 - i0);
		}
	}
}

/* The spike test of one channel, with its residuals e; says where. */
static int spike_channel(const char *name, const char *unit, double unit_scale, const char *about,
			 const double *t, const double *x, const double *e, size_t n, pmm_run_result *res)
{
	pmm_spike sp;
	int st = pmm_quality_spike(x, e, n, &sp);
	if (st != PMM_OK || !sp.found)
		return st;
	res->flags |= PMM_FLAG_SPIKE;
	if (isinf(sp.dev))
		say(res, "spike in %s at t = %.6g s: %.6g %s, so large that its residuals overflow",
		    name, t[sp.at], x[sp.at] / unit_scale, unit);
	else
		say(res, "spike in %s at t = %.6g s: %.6g %s, %.4g %s from the %s (%.3g robust sd; limit %g)",
		    name, t[sp.at], x[sp.at] / unit_scale, unit, sp.dev / unit_scale, unit, about,
		    sp.dev / sp.scale, PMM_SPIKE_LIMIT);
	return PMM_OK;
}

/* Residuals of x[0..n) about its least-squares line over the times t. */
static void line_residuals(const double *t, const double *x, size_t n, double *e)
{
	struct pmm_stats st = pmm_window_stats(t, x, 0, n);
	for (size_t i = 0; i < n; i++)
		e[i] = x[i] - st.mean - st.slope * (t[i] - st.t_mean);
}

int pmm_quality_channels(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
			 const struct columns *cols, size_t i0, size_t i1, const pmm_fourier fit[3],
			 const double *tf, pmm_run_result *res)
{
	(void)c;
	const size_t n = i1 - i0;
	const double *t = s->col[cols->idx[PMM_CH_TIME]] + i0;
	const int ids[3] = {PMM_CH_X, PMM_CH_Y, PMM_CH_N};
	const double *F[3];
	for (int k = 0; k < 3; k++)
		F[k] = cols->idx[ids[k]] >= 0 ? s->col[cols->idx[ids[k]]] : NULL;
	dead_channels(r, F, i0, i1, res);
	double *e = malloc((n ? n : 1) * sizeof *e);
	if (!e)
		return PMM_ENOMEM;
	int st = PMM_OK;
	for (int k = 0; k < 3 && st == PMM_OK; k++) {
		if (!F[k])
			continue;
		const double *x = F[k] + i0;
		if (fit) {
			for (size_t i = 0; i < n; i++) {
				double f;
				pmm_harmonics_eval(&fit[k], tf ? tf[i] : t[i], &f, NULL, NULL);
				e[i] = x[i] - f;
			}
		} else {
			line_residuals(t, x, n, e);
		}
		st = spike_channel(pmm_campaign_channel_key(ids[k]), unit_of(k), 1.0, fit ? "harmonic fit" : "line through the window",
				   t, x, e, n, res);
	}
	/* the channels whose means enter the design rows or the prime system:
	 * the rudder (held in every mode), the carriage speed (U of every
	 * nondimensional value), the propeller rate and eta (the eta terms).
	 * A surge oscillation of the speed stays within about one robust sd of
	 * its line, far below the limit. */
	static const struct {
		int id;
		const char *name, *unit;
		double scale;
	} held[] = {{PMM_CH_RUDDER, "the rudder angle", "deg", DEG},
		    {PMM_CH_SPEED, "the speed", "m/s", 1.0},
		    {PMM_CH_PROPELLER, "the propeller rate", "1/s", 1.0},
		    {PMM_CH_ETA, "eta", "-", 1.0}};
	for (size_t k = 0; k < sizeof held / sizeof held[0] && st == PMM_OK; k++) {
		if (cols->idx[held[k].id] < 0)
			continue;
		const double *x = s->col[cols->idx[held[k].id]] + i0;
		line_residuals(t, x, n, e);
		st = spike_channel(held[k].name, held[k].unit, held[k].scale, "line through the window", t, x, e,
				   n, res);
	}
	free(e);
	return st;
}

void pmm_quality_finite(pmm_run_result *res)
{
	const pmm_component *cs[3] = {&res->X, &res->Y, &res->N};
	const int dynamic = res->omega > 0;
	for (int k = 0; k < 3; k++) {
		const pmm_component *p = cs[k];
		const double v[] = {p->mean, p->in, p->out, p->se_mean, p->se_in, p->se_out, p->sd,
				    p->higher_share, dynamic ? p->snr_estimate : 0};
		static const char *const names[] = {"mean", "in-phase", "out-of-phase", "se of the mean",
						    "se in-phase", "se out-of-phase", "sd",
						    "higher-harmonic share", "A1/se"};
		for (size_t j = 0; j < sizeof v / sizeof v[0]; j++)
			/* snr is inf when the residual is exactly 0: a clean analytic
			 * signal, not an overflow */
			if (isnan(v[j]) || (isinf(v[j]) && j != 8)) {
				res->flags |= PMM_FLAG_NONFINITE;
				say(res, "%c' %s is %g (a force channel overflows?)", "XYN"[k], names[j], v[j]);
				break;
			}
	}
}
