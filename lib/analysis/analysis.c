/* The analysis of one PMM run, from its log to prime-system components.
 *
 * Steps: resolve the channel map against the log's header (SIMMAN 2014 names
 * by default), read the needed columns in SI, check the time base, then either
 * average over the steady window (modes A, B) or fit the motion, measure its
 * frequency, build ship-axis kinematics from the fitted motion, optionally add
 * the model's inertia back to the forces, fit the forces' harmonics at the
 * measured frequency, and refer their phases to the measured motion. */
#include <pmm/analysis.h>
#include <pmm/condition.h>
#include <pmm/mode.h>
#include <pmm/kinematics.h>
#include <pmm/series.h>

#include "analysis_quality.h"
#include "runread.h"
#include "analysis_read.h"
#include "analysis_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define G_ACCEL 9.80665
#define DEG (M_PI / 180.0)

char *pmm_analysis_flags_text(unsigned flags, char *buf, size_t size)
{
	static const char *const names[] = {"frequency", "snr", "harmonics", "trend",
					    "amplitude", "irregular", "short", "mode",
					    "spike", "dead", "nonfinite"};
	size_t n = 0;
	buf[0] = '\0';
	for (unsigned i = 0; i < sizeof names / sizeof names[0]; i++)
		if (flags & (1u << i)) {
			int k = snprintf(buf + n, size > n ? size - n : 0, "%s%s", n ? "|" : "", names[i]);
			n += k > 0 ? (size_t)k : 0;
		}
	if (!flags)
		snprintf(buf, size, "ok");
	return buf;
}

/* ---- reading the channels ---- */

static double *channel(const pmm_series *s, const struct columns *cols, int id)
{
	return cols->idx[id] >= 0 ? s->col[cols->idx[id]] : NULL;
}

/* ---- the time base ---- */

int pmm_run_check_time(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
		       const double *t, double *jitter, double *median_step, pmm_error *err)
{
	size_t n = s->nrow;
	if (n < 8)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "only %zu samples: too short a record to analyse", n);
	for (size_t i = 1; i < n; i++)
		if (!(t[i] > t[i - 1]))
			return pmm_error_set(err, PMM_EDATA, r->file, s->line[i], (long)1,
					     "time %s: %.9g after %.9g on line %u (time stamps must increase)",
					     t[i] == t[i - 1] ? "repeats" : "goes backwards", t[i], t[i - 1],
					     s->line[i - 1]);
	double *dt = malloc((n - 1) * sizeof *dt);
	if (!dt)
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	for (size_t i = 1; i < n; i++)
		dt[i - 1] = t[i] - t[i - 1];
	double med = pmm_nth_smallest(dt, n - 1, (n - 1) / 2);
	free(dt);
	if (median_step)
		*median_step = med;
	double worst = 0;
	for (size_t i = 1; i < n; i++) {
		double step = t[i] - t[i - 1];
		if (step > c->analysis.max_step_ratio * med)
			return pmm_error_set(err, PMM_EDATA, r->file, s->line[i], 1,
					     "gap in the sampling: a step of %.6g s before this line where the "
					     "median step is %.6g s (samples missing; max_step_ratio = %g)",
					     step, med, c->analysis.max_step_ratio);
		double dev = fabs(step - med) / med;
		if (dev > worst)
			worst = dev;
	}
	*jitter = worst;
	return PMM_OK;
}

/* ---- steady runs (A, B) ---- */

static double safe_mean(const double *t, const double *x, size_t i0, size_t i1, double dflt)
{
	return x ? pmm_window_stats(t, x, i0, i1).mean : dflt;
}

static void fill_steady_component(pmm_component *c, struct pmm_stats st, double scale, size_t n)
{
	c->mean = st.mean * scale;
	c->sd = st.sd * scale;
	c->se_mean = c->sd / sqrt((double)n);
	c->in = c->out = 0;
	c->se_in = c->se_out = 0;
	c->higher_share = 0;
	c->snr = NAN;
	c->snr_estimate = NAN;
	double ref = fmax(fabs(st.mean), st.sd);
	c->trend = ref > 0 ? st.trend / ref : 0;
	/* a change smaller than three of its standard errors is noise, not drift */
	c->trend_significant = fabs(st.trend) > 3 * st.se_trend;
}

/* Hands every window sample to fn in the prime system. */
static void emit_samples(const pmm_run_result *res, const double *t, const double *X,
			 const double *Y, const double *N, size_t i0, size_t i1, pmm_sample_fn fn,
			 void *user)
{
	const double q = 0.5 * res->rho * res->U * res->U, L = res->lpp;
	const double fs = 1.0 / (q * L * L), ms = fs / L;
	for (size_t i = i0; i < i1; i++) {
		pmm_state st;
		pmm_kinematics_state(&res->motion, t[i], res->U, res->lpp, res->delta, res->eta, &st);
		double f[3] = {X[i] * fs, Y[i] * fs, N[i] * ms};
		fn(user, t[i], &st, f);
	}
}

static int analyse_steady(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
			  const struct columns *cols, pmm_run_result *res, pmm_sample_fn fn,
			  void *user, const pmm_run_perturbation *pert, pmm_error *err)
{
	const double *t = channel(s, cols, PMM_CH_TIME);
	size_t n = s->nrow;
	double skip = c->analysis.steady_skip_fraction ? c->analysis.steady_skip * (t[n - 1] - t[0])
						       : c->analysis.steady_skip;
	size_t i0 = 0;
	while (i0 < n && t[i0] < t[0] + skip)
		i0++;
	if (n - i0 < 8)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "steady window empty: steady_skip leaves %zu samples", n - i0);
	res->U = safe_mean(t, channel(s, cols, PMM_CH_SPEED), i0, n, r->speed);
	/* the motions of a PMM, a rudder or a yaw rate the mode has no term for */
	int st = pmm_quality_steady_mode(c, r, s, cols, i0, n, res->U, pert, err);
	if (st != PMM_OK)
		return st;
	res->beta = safe_mean(t, channel(s, cols, PMM_CH_YAW), i0, n, r->drift);
	res->delta = safe_mean(t, channel(s, cols, PMM_CH_RUDDER), i0, n, r->rudder);
	res->eta = safe_mean(t, channel(s, cols, PMM_CH_ETA), i0, n, r->eta);
	res->prop_rate = safe_mean(t, channel(s, cols, PMM_CH_PROPELLER), i0, n, NAN);
	res->nused = n - i0;
	res->motion.speed_const = res->U;
	res->motion.yaw_const = res->beta;
	res->t0 = t[i0];
	res->t1 = t[n - 1];
	const pmm_mode_desc *md = pmm_mode_find(r->mode);
	if (md && md->varied == PMM_VARIED_YAW_RATE) {
		/* a steady turn: the measured mean yaw rate, else the nominal; the
		 * model's inertia in it is the centripetal part of the rigid-body
		 * forces (pmm_steady_turn_inertia, analysis_table.h) */
		res->motion.yaw_rate_const = safe_mean(t, channel(s, cols, PMM_CH_YAW_RATE), i0, n, r->yaw_rate);
		if (c->remove_inertia) {
			double fr[3];
			pmm_steady_turn_inertia(c, &res->motion, fr);
			const int ids[3] = {PMM_CH_X, PMM_CH_Y, PMM_CH_N};
			for (int j = 0; j < 3; j++) {
				double *x = channel(s, cols, ids[j]);
				for (size_t i = i0; i < n; i++)
					x[i] += fr[j];
			}
		}
	}
	const pmm_ship *sh = &c->ship;
	double q = 0.5 * sh->rho * res->U * res->U;
	double fscale = 1.0 / (q * sh->lpp * sh->lpp), mscale = fscale / sh->lpp;
	/* a steady turn reports its r' = r L/U where dynamic runs give r'a */
	res->r_amp = res->motion.yaw_rate_const * sh->lpp / res->U;
	fill_steady_component(&res->X, pmm_window_stats(t, channel(s, cols, PMM_CH_X), i0, n), fscale, res->nused);
	fill_steady_component(&res->Y, pmm_window_stats(t, channel(s, cols, PMM_CH_Y), i0, n), fscale, res->nused);
	fill_steady_component(&res->N, pmm_window_stats(t, channel(s, cols, PMM_CH_N), i0, n), mscale, res->nused);
	if (fn)
		emit_samples(res, t, channel(s, cols, PMM_CH_X), channel(s, cols, PMM_CH_Y),
			     channel(s, cols, PMM_CH_N), i0, n, fn, user);
	if (pmm_quality_channels(c, r, s, cols, i0, n, NULL, NULL, res) != PMM_OK)
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	double mt = c->analysis.max_trend;
	const pmm_component *cs[3] = {&res->X, &res->Y, &res->N};
	for (int j = 0; j < 3; j++)
		if (fabs(cs[j]->trend) > mt && cs[j]->trend_significant)
			res->flags |= PMM_FLAG_TREND;
	return PMM_OK;
}

/* ---- dynamic runs (C-F) ---- */

/* The motion channel that carries the phase reference of a mode. */
static int reference_channel(int mode, const struct columns *cols)
{
	const unsigned mo = pmm_mode_motion(mode);
	if (mo & PMM_MOTION_YAW)
		return cols->idx[PMM_CH_YAW] >= 0 ? PMM_CH_YAW : PMM_CH_YAW_RATE;
	if (mo & PMM_MOTION_SWAY)
		return cols->idx[PMM_CH_SWAY] >= 0 ? PMM_CH_SWAY : PMM_CH_SWAY_VEL;
	return PMM_CH_SPEED;
}

/* The frequency of the reference motion. Its precision comes from the
 * length of the record, not the number of samples, and the motion channels
 * are clean, so a long record is searched on every k-th sample (at most
 * 4 000): the search costs many fits, and at high sampling rates it cost
 * more than reading the log. */
static int estimate_frequency(const double *t, size_t n, const double *x, double omega0, double range,
			      int K, double *omega)
{
	const size_t most = 4000;
	if (n <= most)
		return pmm_harmonics_estimate_omega(t, n, x, omega0, range, K, omega);
	size_t k = (n + most - 1) / most, m = (n + k - 1) / k;
	double *buf = malloc(2 * m * sizeof *buf);
	if (!buf)
		return PMM_ENOMEM;
	for (size_t i = 0; i < m; i++) {
		buf[i] = t[i * k];
		buf[m + i] = x[i * k];
	}
	int st = pmm_harmonics_estimate_omega(buf, m, buf + m, omega0, range, K, omega);
	free(buf);
	return st;
}

/* The analysis window of a full log: at the nominal frequency, then the
 * frequency measured on the reference motion (or omega_fixed when > 0: the
 * uncertainty analysis holds the measured frequency while it perturbs the
 * inputs), then the window again. */
static int log_window(const pmm_analysis_opts *a, const pmm_run *r, const double *t, size_t n,
		      const double *refx, int ref, int K, double omega_fixed, double *omega, size_t *i0,
		      size_t *i1, double *periods, pmm_error *err)
{
	int st = pmm_harmonics_window(t, n, r->omega, a->skip_periods, a->whole_periods, K, i0, i1, periods);
	if (st != PMM_OK)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s': the record (%.4g s) is too short for %g skipped period(s) "
				     "and one analysed period at omega = %.4g rad/s",
				     r->id, t[n - 1] - t[0], a->skip_periods, r->omega);
	if (omega_fixed > 0)
		*omega = omega_fixed;
	else
		st = estimate_frequency(t + *i0, *i1 - *i0, refx + *i0, r->omega, a->frequency_search, K, omega);
	if (st != PMM_OK)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s': no frequency of the %s channel within %g %% of the nominal "
				     "%.4g rad/s (is the frequency right?)",
				     r->id, pmm_campaign_channel_key(ref), 100 * a->frequency_search, r->omega);
	st = pmm_harmonics_window(t, n, *omega, a->skip_periods, a->whole_periods, K, i0, i1, periods);
	if (st != PMM_OK)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0, "run '%s': record too short", r->id);
	return PMM_OK;
}

/* One averaged cycle (or one built from Fourier coefficients): all of it,
 * at the nominal frequency the cycle was averaged at; evenly sampled over
 * [0, T) it spans one period. */
static int cycle_window(const pmm_run *r, const double *t, size_t n, double *omega, size_t *i0,
			size_t *i1, double *periods, pmm_error *err)
{
	*omega = r->omega;
	*i0 = 0;
	*i1 = n;
	double dt = n > 1 ? (t[n - 1] - t[0]) / (double)(n - 1) : 0;
	*periods = (t[n - 1] - t[0] + dt) * r->omega / (2 * M_PI);
	if (fabs(*periods - 1) > 0.02)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s' (input = %s): the record spans %.4g periods at the nominal "
				     "%.4g rad/s; an averaged cycle spans one (t from 0 to T - dt)", r->id,
				     r->input == PMM_INPUT_CYCLE ? "cycle" : "fourier", *periods, r->omega);
	return PMM_OK;
}

/* Fits the motion signals present (sway and yaw, each given as a position
 * or as a rate) in one pass over the shared time base, and turns rates into
 * positions. has[c] says which of out[0] (sway) and out[1] (yaw) were
 * fitted. */
static int fit_motions(const double *t, size_t i0, size_t n, const double *pos[2],
		       const double *rate[2], double omega, int K, pmm_fourier out[2], int has[2])
{
	const double *x[2];
	int which[2];
	size_t nch = 0;
	for (int c = 0; c < 2; c++) {
		has[c] = 0;
		if (pos[c] || rate[c]) {
			x[nch] = (pos[c] ? pos[c] : rate[c]) + i0;
			which[nch++] = c;
		}
	}
	if (nch == 0)
		return PMM_OK;
	pmm_fourier f[2];
	int st = pmm_harmonics_fit(t + i0, n, x, nch, omega, 0.0, K, f);
	if (st != PMM_OK)
		return st;
	for (size_t j = 0; j < nch; j++) {
		int c = which[j];
		if (pos[c]) {
			out[c] = f[j];
		} else {
			double drift;
			pmm_kinematics_integrate(&f[j], &out[c], &drift);
		}
		has[c] = 1;
	}
	return PMM_OK;
}

/* The time origin that makes the reference motion a pure sine (sway, surge)
 * or a pure cosine (yaw) at the fundamental. */
static double reference_origin(const pmm_fourier *f, int yaw)
{
	double a = f->a[1], b = f->b[1];
	/* a cos(wt) + b sin(wt) = R sin(w t + phi), phi = atan2(a, b): sine origin
	 * at t = -phi/w; as a cosine R cos(w t - th), th = atan2(b, a): t = th/w */
	double ph = yaw ? atan2(b, a) : -atan2(a, b);
	return f->t0 + ph / f->omega;
}

static int motion_mismatch(const pmm_campaign *c, const pmm_run *r, const char *what, double amp,
			   const char *unit, double tol, pmm_error *err)
{
	return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
			     "run '%s' is declared mode %c (%s) but its %s amplitude is %.4g %s "
			     "(threshold %.4g %s): the motion does not match the mode",
			     r->id, r->mode, pmm_mode_name(r->mode), what, amp, unit, tol, unit);
}

static int check_mode_motion(const pmm_campaign *c, const pmm_run *r, const pmm_run_result *res,
			     pmm_error *err)
{
	const pmm_analysis_opts *a = &c->analysis;
	/* a dynamic motion must clearly exceed what a static run may show: a
	 * quarter of the static tolerance (1 mm and 0.125 deg by default) */
	double ytol = a->static_sway_tol / 4, ptol = a->static_yaw_tol / 4;
	const unsigned motion = pmm_mode_motion(r->mode);
	int wants_sway = (motion & PMM_MOTION_SWAY) != 0;
	int wants_yaw = (motion & PMM_MOTION_YAW) != 0;
	int surge = (motion & PMM_MOTION_SURGE) != 0;
	if (wants_sway && res->sway_amp < ytol)
		return motion_mismatch(c, r, "sway", res->sway_amp, "m", ytol, err);
	if (wants_yaw && res->yaw_amp < ptol)
		return motion_mismatch(c, r, "yaw", res->yaw_amp / DEG, "deg", ptol / DEG, err);
	ytol = a->static_sway_tol;
	ptol = a->static_yaw_tol;
	if (wants_sway && !wants_yaw && res->yaw_amp > ptol)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s' is declared mode %c (%s) but its yaw angle oscillates "
				     "with %.3g deg (threshold %.3g deg): the motion does not match the mode",
				     r->id, r->mode, pmm_mode_name(r->mode), res->yaw_amp / DEG, ptol / DEG);
	if (surge && (res->sway_amp > ytol || res->yaw_amp > ptol))
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s' is declared mode %c (%s) but it sways or yaws: the motion "
				     "does not match the mode", r->id, r->mode, pmm_mode_name(r->mode));
	if (surge && res->surge_amp < ytol / 4)
		return motion_mismatch(c, r, "surge", res->surge_amp, "m", ytol / 4, err);
	return PMM_OK;
}

static void nominal_amplitude_check(const pmm_run *r, pmm_run_result *res)
{
	const double pairs[3][2] = {{r->sway_amplitude, res->sway_amp},
				    {r->yaw_amplitude, res->yaw_amp},
				    {r->surge_amplitude, res->surge_amp}};
	for (int i = 0; i < 3; i++)
		if (pairs[i][0] > 0 && fabs(pairs[i][1] / pairs[i][0] - 1) > 0.1)
			res->flags |= PMM_FLAG_AMPLITUDE;
}

static void fill_dynamic_component(pmm_component *c, const pmm_fourier *f, int yaw_ref)
{
	c->mean = f->c0;
	c->se_mean = f->se_c0;
	/* sway reference: A cos + B sin, B in-phase; yaw reference: A sin + B cos, B in-phase */
	if (yaw_ref) {
		c->in = f->a[1];
		c->se_in = f->se_a[1];
		c->out = f->b[1];
		c->se_out = f->se_b[1];
	} else {
		c->in = f->b[1];
		c->se_in = f->se_b[1];
		c->out = f->a[1];
		c->se_out = f->se_a[1];
	}
	c->sd = f->rms_residual;
	c->higher_share = f->higher_share;
	c->snr = f->snr;
	c->snr_estimate = f->snr_estimate;
	c->trend = 0;
}

static void scale_fourier(pmm_fourier *f, double s)
{
	f->c0 *= s;
	f->se_c0 *= s;
	for (int k = 1; k <= f->K; k++) {
		f->a[k] *= s;
		f->b[k] *= s;
		f->se_a[k] *= s;
		f->se_b[k] *= s;
	}
	f->rms_residual *= s;
	f->rms_signal *= s;
}

/* An error of the motion's amplitude: the fitted oscillation (harmonics
 * 1..K) scaled, its mean (the drift) and its phase left alone. */
static void scale_oscillation(pmm_fourier *f, double g)
{
	for (int k = 1; k <= f->K; k++) {
		f->a[k] *= 1 + g;
		f->b[k] *= 1 + g;
	}
}

static void perturb_motion(pmm_motion *mo, const pmm_run_perturbation *p)
{
	if (mo->has_sway && p->motion_gain[0] != 0)
		scale_oscillation(&mo->sway, p->motion_gain[0]);
	if (mo->has_yaw && p->motion_gain[1] != 0)
		scale_oscillation(&mo->yaw, p->motion_gain[1]);
	if (mo->has_speed && p->motion_gain[2] != 0)
		scale_oscillation(&mo->speed, p->motion_gain[2]);
}

/* The working state of a dynamic analysis, passed between its steps. */
struct dynamic {
	const double *t;       /* the log's time stamps */
	size_t n, i0, i1, m;   /* samples of the log; the window [i0, i1), m = i1 - i0 */
	double omega, periods; /* the measured (or nominal) frequency; periods analysed */
	unsigned motion;       /* PMM_MOTION_* of the mode */
	int yaw_ref, surge;    /* the phase reference is the yaw; the mode is surge */
	pmm_motion mo;         /* the fitted motion */
	double vmax;           /* largest |v| about the mean drift over the window, m/s */
	double *tf;            /* the force samples' own times when they lag the motion (or NULL) */
	pmm_fourier ff[3];     /* the forces' fits: SI, then prime and referred to the motion */
};

/* A motion channel that does not move cannot give the frequency: say that
 * the mode is wrong rather than that the frequency is. */
static int reference_moves(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
			   const struct columns *cols, const struct dynamic *d, pmm_error *err)
{
	const pmm_analysis_opts *a = &c->analysis;
	int ref = reference_channel(r->mode, cols);
	const double *x = channel(s, cols, ref);
	if (!x)  /* a surge run without a speed channel: said by the fit */
		return PMM_OK;
	/* the second half of the record: past any start-up ramp */
	struct pmm_stats sr = pmm_window_stats(d->t, x, d->n / 2, d->n);
	/* the speed is the rate of the surge displacement */
	int rate = (ref == PMM_CH_SWAY_VEL || ref == PMM_CH_YAW_RATE || ref == PMM_CH_SPEED);
	double amp = sr.sd * M_SQRT2 / (rate ? r->omega : 1.0);
	double tol = (d->yaw_ref ? a->static_yaw_tol : a->static_sway_tol) / 4;
	if (amp < tol)
		return d->yaw_ref ? motion_mismatch(c, r, "yaw", amp / DEG, "deg", tol / DEG, err)
				  : motion_mismatch(c, r, d->surge ? "surge" : "sway", amp, "m", tol, err);
	return PMM_OK;
}

/* The motion over the window: the carriage speed (a motion only in surge,
 * F: elsewhere its fluctuations are noise, and differentiating their fit
 * would put that noise into u. and, through m u., into the inertia
 * removed), the sway and the yaw; then the amplitudes, checked against the
 * mode. */
static int fit_motion(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
		      const struct columns *cols, const pmm_run_perturbation *pert, struct dynamic *d,
		      pmm_run_result *res, pmm_error *err)
{
	const double *t = d->t;
	const size_t i0 = d->i0, m = d->m;
	const int K = c->analysis.harmonics;
	pmm_motion *mo = &d->mo;
	const double *speed = channel(s, cols, PMM_CH_SPEED);
	const double *sway = channel(s, cols, PMM_CH_SWAY), *swayv = channel(s, cols, PMM_CH_SWAY_VEL);
	const double *yaw = channel(s, cols, PMM_CH_YAW), *yawr = channel(s, cols, PMM_CH_YAW_RATE);
	int st = PMM_OK;
	if (speed && d->surge) {
		st = pmm_harmonics_fit(t + i0, m, (const double *const[]){speed + i0}, 1, d->omega, 0.0, K,
				      &mo->speed);
		mo->has_speed = (st == PMM_OK);
	} else {
		mo->speed_const = speed ? pmm_window_stats(t, speed, i0, d->i1).mean : r->speed;
	}
	if (st == PMM_OK) {
		const double *pos[2] = {sway, yaw}, *rate[2] = {swayv, yawr};
		pmm_fourier fm[2];
		int has[2];
		st = fit_motions(t, i0, m, pos, rate, d->omega, K, fm, has);
		if (st == PMM_OK && has[0]) {
			mo->sway = fm[0];
			mo->has_sway = 1;
		}
		if (st == PMM_OK && has[1]) {
			mo->yaw = fm[1];
			mo->has_yaw = 1;
		}
	}
	if (st == PMM_OK && !yaw && !yawr)
		mo->yaw_const = r->drift;
	if (st != PMM_OK)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s': the motion channels cannot be fitted (%s)", r->id, pmm_error_string(st));
	if (pert)
		perturb_motion(mo, pert);

	res->U = mo->has_speed ? mo->speed.c0 : mo->speed_const;
	res->sway_amp = mo->has_sway ? pmm_harmonics_amplitude(&mo->sway, 1) : 0;
	res->yaw_amp = mo->has_yaw ? pmm_harmonics_amplitude(&mo->yaw, 1) : 0;
	res->surge_amp = mo->has_speed ? pmm_harmonics_amplitude(&mo->speed, 1) / d->omega : 0;
	return check_mode_motion(c, r, res, err);
}

/* The ship-axis kinematics of every window sample from the fitted motion
 * and, if asked, the model's inertia added back to the force samples (in
 * place); d->vmax. */
static int add_inertia(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
		       const struct columns *cols, const pmm_run_perturbation *pert, struct dynamic *d,
		       pmm_run_result *res, pmm_error *err)
{
	const double *t = d->t;
	const size_t i0 = d->i0, i1 = d->i1, m = d->m;
	const double omega = d->omega;
	const pmm_motion *mo = &d->mo;
	double *X = channel(s, cols, PMM_CH_X) + i0, *Y = channel(s, cols, PMM_CH_Y) + i0;
	double *N = channel(s, cols, PMM_CH_N) + i0;
	double vmax = 0;
	/* evenly sampled: rotate the motion's phase from sample to sample (one
	 * cos and sin every 1024 samples keeps the rotation exact) */
	const double tau = pert ? pert->force_delay : 0;
	if (tau != 0) {
		if (!(d->tf = malloc(m * sizeof *d->tf)))
			return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
		for (size_t i = 0; i < m; i++)
			d->tf[i] = t[i0 + i] + tau;
	}
	const double *tf = d->tf;
	const int even = res->jitter < 1e-9 && tau == 0;
	const double h = (t[i1 - 1] - t[i0]) / (double)(m > 1 ? m - 1 : 1);
	const double cr = cos(omega * h), sr = sin(omega * h);
	double cp = 1, sp = 0;
	for (size_t i = 0; i < m; i++) {
		pmm_kin k;
		if (!even) {
			pmm_kinematics_at(mo, tf ? tf[i] : t[i0 + i], &k);
		} else {
			if (i % 1024 == 0) {
				cp = cos(omega * t[i0 + i]);
				sp = sin(omega * t[i0 + i]);
			} else {
				double cn = cp * cr - sp * sr;
				sp = sp * cr + cp * sr;
				cp = cn;
			}
			pmm_kinematics_at_phase(mo, cp, sp, &k);
		}
		if (fabs(k.v + mo->yaw.c0 * k.u) > vmax)  /* v oscillation about the mean drift */
			vmax = fabs(k.v + mo->yaw.c0 * k.u);
		if (c->remove_inertia) {
			double xr, yr, nr;
			pmm_kinematics_rigid_body(&c->ship, &k, &xr, &yr, &nr);
			X[i] += xr;
			Y[i] += yr;
			N[i] += nr;
		}
	}
	d->vmax = vmax;
	pmm_run_inertia_flags(c, 1, res);
	return PMM_OK;
}

/* The forces' harmonics at the measured frequency, the channel checks on
 * their residuals, and the phases referred to the measured motion. */
static int fit_forces(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
		      const struct columns *cols, struct dynamic *d, pmm_run_result *res, pmm_error *err)
{
	const size_t i0 = d->i0, m = d->m;
	const double *fx[3] = {channel(s, cols, PMM_CH_X) + i0, channel(s, cols, PMM_CH_Y) + i0,
			       channel(s, cols, PMM_CH_N) + i0};
	pmm_fourier *ff = d->ff;
	int st = pmm_harmonics_fit(d->tf ? d->tf : d->t + i0, m, fx, 3, d->omega, 0.0, c->analysis.harmonics, ff);
	if (st != PMM_OK) {
		/* the likely cause: a sample so large that the sums overflow */
		size_t at = 0;
		int k = 0;
		for (int j = 0; j < 3; j++)
			for (size_t i = 0; i < m; i++)
				if (!(fabs(fx[j][i]) <= fabs(fx[k][at]))) {
					k = j;
					at = i;
				}
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s': the force channels cannot be fitted (%s); the largest sample is "
				     "%c = %.6g at t = %.6g s (a corrupt or overflowing sample?)", r->id,
				     pmm_error_string(st), "XYN"[k], fx[k][at], d->t[i0 + at]);
	}
	if (pmm_quality_channels(c, r, s, cols, i0, d->i1, ff, d->tf, res) != PMM_OK)
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	const pmm_motion *mo = &d->mo;
	const pmm_fourier *rf = d->yaw_ref ? &mo->yaw : (d->surge ? &mo->speed : &mo->sway);
	/* surge: the displacement is a pure sine when the speed is a pure cosine */
	double t_ref = reference_origin(rf, d->yaw_ref || d->surge);
	for (int j = 0; j < 3; j++)
		pmm_harmonics_shift(&ff[j], t_ref);
	res->motion = *mo;
	if (mo->has_sway)
		pmm_harmonics_shift(&res->motion.sway, t_ref);
	if (mo->has_yaw)
		pmm_harmonics_shift(&res->motion.yaw, t_ref);
	if (mo->has_speed)
		pmm_harmonics_shift(&res->motion.speed, t_ref);
	if (mo->has_sway && mo->has_yaw) {
		pmm_fourier sw = mo->sway;
		pmm_harmonics_shift(&sw, t_ref);
		/* yaw is cos(wt) at t_ref; sway = A sin(wt + phase) */
		res->sway_phase = atan2(sw.a[1], sw.b[1]);
	}
	return PMM_OK;
}

/* The result in the prime system: the components, the frequency, the
 * window, the means of the other channels, the kinematic amplitudes. */
static void fill_dynamic_result(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
				const struct columns *cols, struct dynamic *d, pmm_run_result *res)
{
	const pmm_ship *sh = &c->ship;
	const double U = res->U, L = sh->lpp, omega = d->omega;
	const double *t = d->t;
	const size_t i0 = d->i0, i1 = d->i1;
	double q = 0.5 * sh->rho * U * U;
	pmm_fourier *ff = d->ff;
	scale_fourier(&ff[0], 1.0 / (q * L * L));
	scale_fourier(&ff[1], 1.0 / (q * L * L));
	scale_fourier(&ff[2], 1.0 / (q * L * L * L));
	res->fx = ff[0];
	res->fy = ff[1];
	res->fn_ = ff[2];
	fill_dynamic_component(&res->X, &ff[0], d->yaw_ref);
	fill_dynamic_component(&res->Y, &ff[1], d->yaw_ref);
	fill_dynamic_component(&res->N, &ff[2], d->yaw_ref);

	res->omega = omega;
	res->omega_prime = omega * L / U;
	res->periods = d->periods;
	res->nused = d->m;
	res->t0 = t[i0];
	res->t1 = t[i1 - 1];
	res->beta = d->mo.has_yaw ? d->mo.yaw.c0 : r->drift;
	res->delta = safe_mean(t, channel(s, cols, PMM_CH_RUDDER), i0, i1, r->rudder);
	res->eta = safe_mean(t, channel(s, cols, PMM_CH_ETA), i0, i1, r->eta);
	res->prop_rate = safe_mean(t, channel(s, cols, PMM_CH_PROPELLER), i0, i1, NAN);
	res->v_amp = res->sway_amp * omega / U;
	res->vdot_amp = res->sway_amp * omega * omega * L / (U * U);
	res->r_amp = res->yaw_amp * omega * L / U;
	res->rdot_amp = res->yaw_amp * omega * omega * L * L / (U * U);
	res->u_amp = res->surge_amp * omega / U;
	res->udot_amp = res->surge_amp * omega * omega * L / (U * U);
}

/* The quality flags of the harmonic analysis proper. */
static void dynamic_flags(const pmm_campaign *c, const pmm_run *r, const struct dynamic *d,
			  pmm_run_result *res)
{
	const pmm_analysis_opts *a = &c->analysis;
	const double U = res->U;
	if (fabs(d->omega / r->omega - 1) > a->max_frequency_error)
		res->flags |= PMM_FLAG_FREQUENCY;
	/* judged on the forces the motion excites at its own frequency: Y and N
	 * in sway and yaw (X oscillates at 2w there), X in surge; and on how
	 * well the fit determines their first harmonic, not on the per-sample
	 * ratio: a long, fast, unfiltered log of a clean signal is good data */
	double snr = d->surge ? res->X.snr_estimate : fmin(res->Y.snr_estimate, res->N.snr_estimate);
	double higher = d->surge ? res->X.higher_share : fmax(res->Y.higher_share, res->N.higher_share);
	if (snr < a->min_snr)
		res->flags |= PMM_FLAG_SNR;
	if (higher > a->max_higher_share)
		res->flags |= PMM_FLAG_HARMONICS;
	if (d->periods < 2 && r->input == PMM_INPUT_LOG)
		res->flags |= PMM_FLAG_SHORT;  /* an averaged cycle is one period by design */
	if (d->yaw_ref && !(d->motion & PMM_MOTION_SWAY) && d->vmax / U > 0.25 * res->yaw_amp)
		res->flags |= PMM_FLAG_MODE;  /* the heading is not tangent to the path */
	if (d->yaw_ref && (d->motion & PMM_MOTION_SWAY) && d->vmax / U < 0.05 * res->yaw_amp)
		res->flags |= PMM_FLAG_MODE;  /* looks like pure yaw */
	nominal_amplitude_check(r, res);
}

static int analyse_dynamic(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
			   const struct columns *cols, pmm_run_result *res, pmm_sample_fn fn,
			   void *user, const pmm_run_perturbation *pert, pmm_error *err)
{
	struct dynamic d = {0};
	d.t = channel(s, cols, PMM_CH_TIME);
	d.n = s->nrow;
	d.motion = pmm_mode_motion(r->mode);
	d.yaw_ref = (d.motion & PMM_MOTION_YAW) != 0;
	d.surge = (d.motion & PMM_MOTION_SURGE) != 0;
	int st = reference_moves(c, r, s, cols, &d, err);
	if (st == PMM_OK) {
		int ref = reference_channel(r->mode, cols);
		st = r->input != PMM_INPUT_LOG
			     ? cycle_window(r, d.t, d.n, &d.omega, &d.i0, &d.i1, &d.periods, err)
			     : log_window(&c->analysis, r, d.t, d.n, channel(s, cols, ref), ref,
					  c->analysis.harmonics, pert ? pert->omega : 0, &d.omega, &d.i0, &d.i1,
					  &d.periods, err);
		d.m = d.i1 - d.i0;
	}
	if (st == PMM_OK)
		st = fit_motion(c, r, s, cols, pert, &d, res, err);
	if (st == PMM_OK)
		st = add_inertia(c, r, s, cols, pert, &d, res, err);
	if (st == PMM_OK)
		st = fit_forces(c, r, s, cols, &d, res, err);
	free(d.tf);
	if (st != PMM_OK)
		return st;
	fill_dynamic_result(c, r, s, cols, &d, res);
	dynamic_flags(c, r, &d, res);
	if (fn)
		emit_samples(res, d.t, channel(s, cols, PMM_CH_X), channel(s, cols, PMM_CH_Y),
			     channel(s, cols, PMM_CH_N), d.i0, d.i1, fn, user);
	return PMM_OK;
}

int pmm_analysis_run(const pmm_campaign *c, const pmm_run *r, pmm_run_result *res, pmm_error *err)
{
	return pmm_analysis_run_samples(c, r, res, NULL, NULL, err);
}

/* The analysis of a run whose channels are read (s, in SI, columns cols). */
static int analyse_series(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
			  const struct columns *cols, pmm_run_result *res, pmm_sample_fn fn, void *user,
			  const pmm_run_perturbation *pert, pmm_error *err)
{
	res->nsamples = s->nrow;
	int st = pmm_run_check_time(c, r, s, channel(s, cols, PMM_CH_TIME), &res->jitter, NULL, err);
	if (st == PMM_OK && res->jitter > 0.01)
		res->flags |= PMM_FLAG_IRREGULAR;
	if (st == PMM_OK)
		st = pmm_mode_is_dynamic(r->mode) ? analyse_dynamic(c, r, s, cols, res, fn, user, pert, err)
						   : analyse_steady(c, r, s, cols, res, fn, user, pert, err);
	if (st == PMM_OK && !(res->U > 0))
		st = pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				   "run '%s': the mean carriage speed is %.4g m/s; the prime system needs U > 0",
				   r->id, res->U);
	/* a speed that is positive but tiny (1e-200 m/s) makes 1/2 rho U^2
	 * underflow: the prime forces would be infinite, yet flagged ok */
	const pmm_component *comp[] = {&res->X, &res->Y, &res->N};
	for (int k = 0; st == PMM_OK && k < 3; k++)
		if (!isfinite(comp[k]->mean) || !isfinite(comp[k]->in) || !isfinite(comp[k]->out))
			st = pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
					   "run '%s': %c' is not finite in the prime system (mean carriage "
					   "speed %.4g m/s)", r->id, "XYN"[k], res->U);
	if (st == PMM_OK)
		pmm_quality_finite(res);
	if (st == PMM_OK) {
		res->Fn = res->U / sqrt(G_ACCEL * c->ship.lpp);
		res->lpp = c->ship.lpp;
		/* a steady run accelerates only in a turn (the centripetal forces) */
		if (!pmm_mode_is_dynamic(r->mode))
			pmm_run_inertia_flags(c, res->motion.yaw_rate_const != 0, res);
		/* its test condition (pmm/condition.h); a perturbed analysis is not
		 * judged against the nominal speed */
		st = pmm_run_condition_apply(c, r, res, pert == NULL, err);
	}
	return st;
}

static int start_result(const pmm_campaign *c, const pmm_run *r, pmm_run_result *res, pmm_error *err)
{
	if (!c || !r || !res)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	pmm_error_gsl_quiet();
	memset(res, 0, sizeof *res);
	snprintf(res->id, sizeof res->id, "%s", r->id);
	res->mode = r->mode;
	res->h_T = r->h_T;
	res->omega_nominal = pmm_mode_is_dynamic(r->mode) ? r->omega : NAN;
	res->omega = res->omega_prime = res->periods = NAN;
	res->sway_phase = NAN;
	res->lpp = c->ship.lpp;
	res->rho = c->ship.rho;
	return pmm_quality_nominal(r, err);
}

int pmm_analysis_run_samples(const pmm_campaign *c, const pmm_run *r, pmm_run_result *res,
			    pmm_sample_fn fn, void *user, pmm_error *err)
{
	int st = start_result(c, r, res, err);
	if (st != PMM_OK)
		return st;
	if (pmm_run_is_table(r))  /* means from a steady-force table: no samples */
		return pmm_analyse_table_run(c, r, NULL, res, err);
	pmm_series *s = NULL;
	struct columns cols;
	st = pmm_run_read_channels(c, r, &s, &cols, res->note, sizeof res->note, err);
	if (st != PMM_OK)
		return st;
	st = analyse_series(c, r, s, &cols, res, fn, user, NULL, err);
	pmm_series_free(s);
	return st;
}

int pmm_run_analyse_read(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
			 const struct columns *cols, pmm_run_result *res, pmm_error *err)
{
	int st = start_result(c, r, res, err);
	return st != PMM_OK ? st : analyse_series(c, r, s, cols, res, NULL, NULL, NULL, err);
}

/* ---- a run's channels held in memory, analysed with perturbed inputs ---- */

struct pmm_run_log {
	pmm_series *s;
	struct columns cols;
	char note[sizeof ((pmm_run_result *)0)->note]; /* what the reading and preprocessing said */
};

int pmm_analysis_log_read(const pmm_campaign *c, const pmm_run *r, pmm_run_log **out, pmm_error *err)
{
	if (!c || !r || !out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	pmm_run_log *l = calloc(1, sizeof *l);
	if (!l)
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	if (pmm_run_is_table(r)) {  /* no log: the table's means are perturbed instead */
		*out = l;
		return PMM_OK;
	}
	int st = pmm_run_read_channels(c, r, &l->s, &l->cols, l->note, sizeof l->note, err);
	if (st != PMM_OK) {
		free(l);
		return st;
	}
	*out = l;
	return PMM_OK;
}

void pmm_analysis_log_free(pmm_run_log *l)
{
	if (!l)
		return;
	pmm_series_free(l->s);
	free(l);
}

int pmm_analysis_run_log(const pmm_campaign *c, const pmm_run *r, const pmm_run_log *log,
			const pmm_run_perturbation *p, pmm_run_result *res, pmm_error *err)
{
	int st = start_result(c, r, res, err);
	if (st != PMM_OK)
		return st;
	if (!log)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	if (pmm_run_is_table(r))
		return pmm_analyse_table_run(c, r, p, res, err);
	snprintf(res->note, sizeof res->note, "%s", log->note);
	const pmm_series *s0 = log->s;
	const size_t n = s0->nrow, nc = s0->ncol;
	double *buf = malloc((n > 0 && nc > 0 ? n * nc : 1) * sizeof *buf);
	double **col = malloc((nc ? nc : 1) * sizeof *col);
	if (!buf || !col) {
		free(buf);
		free(col);
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	}
	for (size_t j = 0; j < nc; j++) {
		col[j] = buf + j * n;
		memcpy(col[j], s0->col[j], n * sizeof *buf);
	}
	pmm_run rr = *r;
	if (p) {
		for (int id = 0; id < PMM_CH_COUNT; id++) {
			double g = p->gain[id], o = p->offset[id];
			if (id == PMM_CH_TIME || (g == 0 && o == 0) || log->cols.idx[id] < 0)
				continue;
			double *x = col[log->cols.idx[id]];
			for (size_t i = 0; i < n; i++)
				x[i] = x[i] * (1 + g) + o;
		}
		/* the nominal values stand in for channels the log does not have */
		rr.speed = r->speed * (1 + p->gain[PMM_CH_SPEED]) + p->offset[PMM_CH_SPEED];
		rr.drift = r->drift * (1 + p->gain[PMM_CH_YAW]) + p->offset[PMM_CH_YAW];
		rr.rudder = r->rudder * (1 + p->gain[PMM_CH_RUDDER]) + p->offset[PMM_CH_RUDDER];
	}
	pmm_series s = *s0;
	s.col = col;
	st = analyse_series(c, &rr, &s, &log->cols, res, NULL, NULL, p, err);
	free(col);
	free(buf);
	return st;
}
