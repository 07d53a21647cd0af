/* Channel preprocessing, between reading a log in SI and analysing it:
 * per-channel offsets; zero readings (the means of X, Y, N with the model at
 * rest, from a window of the run or from a separate zero run) subtracted;
 * the yaw moment moved from the dynamometer's reference point to the origin
 * of the derivatives, N = N_meas + x Y; an optional zero-phase low-pass
 * filter and decimation. The order is fixed and documented
 * (docs/campaign-format.md), and every step is said in the run's note. */
#include "runread.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const int forces[3] = {PMM_CH_X, PMM_CH_Y, PMM_CH_N};

static void note_add(char *note, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void note_add(char *note, size_t size, const char *fmt, ...)
{
	if (!note || size == 0)
		return;
	size_t k = strlen(note);
	if (k && k + 2 < size) {
		memcpy(note + k, "; ", 3);
		k += 2;
	}
	if (k + 1 >= size)
		return;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(note + k, size - k, fmt, ap);
	va_end(ap);
}

static double *chan(pmm_series *s, const struct columns *cols, int id)
{
	return cols->idx[id] >= 0 ? s->col[cols->idx[id]] : NULL;
}

/* The means of X, Y, N of a zero run's log (read like the run's own, with
 * its channels, units and gauges, but without preprocessing). */
static int zero_run_means(const pmm_campaign *c, const pmm_run *r, double mean[3], size_t *n,
			  pmm_error *err)
{
	pmm_run z = *r;
	snprintf(z.file, sizeof z.file, "%s", r->pre.zero);
	z.mode = PMM_MODE_A;  /* a steady mode: needs time, X, Y, N */
	pmm_series *s;
	struct columns cols;
	int st = pmm_run_read_raw(c, &z, &s, &cols, NULL, 0, err);
	if (st != PMM_OK)
		return st;
	for (int j = 0; j < 3; j++) {
		const double *x = chan(s, &cols, forces[j]);
		double sum = 0;
		for (size_t i = 0; i < s->nrow; i++)
			sum += x[i];
		mean[j] = sum / (double)s->nrow;
	}
	*n = s->nrow;
	pmm_series_free(s);
	return PMM_OK;
}

/* Drops the first k samples of s. */
static void drop_head(pmm_series *s, size_t k)
{
	for (size_t j = 0; j < s->ncol; j++)
		memmove(s->col[j], s->col[j] + k, (s->nrow - k) * sizeof *s->col[j]);
	memmove(s->line, s->line + k, (s->nrow - k) * sizeof *s->line);
	s->nrow -= k;
}

/* The second-order Butterworth low-pass by the bilinear transform (cut-off
 * fc, sampling fs): y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2. */
struct biquad {
	double b0, b1, b2, a1, a2;
};

static struct biquad butter2(double fc, double fs)
{
	double K = tan(M_PI * fc / fs), nrm = 1.0 / (1.0 + M_SQRT2 * K + K * K);
	struct biquad q;
	q.b0 = K * K * nrm;
	q.b1 = 2 * q.b0;
	q.b2 = q.b0;
	q.a1 = 2 * (K * K - 1) * nrm;
	q.a2 = (1 - M_SQRT2 * K + K * K) * nrm;
	return q;
}

/* One pass over x[0..n) with step dir (+1 forward, -1 backward), the
 * filter's state started at rest on the first value (a constant passes
 * unchanged from the first sample). */
static void biquad_pass(const struct biquad *q, double *x, size_t n, int dir)
{
	size_t i = dir > 0 ? 0 : n - 1;
	double x1 = x[i], x2 = x[i], y1 = x[i], y2 = x[i];
	for (size_t k = 0; k < n; k++, i += (size_t)dir) {
		double y = q->b0 * x[i] + q->b1 * x1 + q->b2 * x2 - q->a1 * y1 - q->a2 * y2;
		x2 = x1;
		x1 = x[i];
		y2 = y1;
		y1 = y;
		x[i] = y;
	}
}

void pmm_lowpass_zero_phase(double *x, size_t n, double fc, double fs, double *work)
{
	if (n < 2)
		return;
	/* odd reflection at both ends (as filtfilt pads), so that the start-up
	 * of each pass falls outside the record */
	size_t pad = (size_t)ceil(3.0 * fs / fc);
	if (pad > n - 1)
		pad = n - 1;
	size_t m = n + 2 * pad;
	for (size_t k = 0; k < pad; k++) {
		work[pad - 1 - k] = 2 * x[0] - x[k + 1];
		work[pad + n + k] = 2 * x[n - 1] - x[n - 2 - k];
	}
	memcpy(work + pad, x, n * sizeof *x);
	struct biquad q = butter2(fc, fs);
	biquad_pass(&q, work, m, +1);
	biquad_pass(&q, work, m, -1);
	memcpy(x, work + pad, n * sizeof *x);
}

/* The low-pass filter and the decimation of every channel but time. */
static int filter_and_decimate(const pmm_run *r, pmm_series *s, const struct columns *cols, char *note,
			       size_t notesize, pmm_error *err)
{
	const pmm_preprocess *pre = &r->pre;
	int k = pre->decimate > 1 ? pre->decimate : 1;
	double fc = pre->lowpass;
	if (!(fc > 0) && k == 1)
		return PMM_OK;
	const double *t = chan(s, cols, PMM_CH_TIME);
	size_t n = s->nrow;
	if (!t || n < 8)
		return PMM_OK;  /* the time check says what is wrong */
	double fs = (double)(n - 1) / (t[n - 1] - t[0]);
	const char *auto_fc = "";
	if (!(fc > 0)) {
		fc = 0.4 * fs / k;  /* 80 % of the new Nyquist frequency */
		auto_fc = " (chosen for the decimation)";
	}
	if (!(fc < 0.5 * fs))
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s': lowpass = %g Hz is not below the Nyquist frequency %g Hz of "
				     "the log (%g Hz sampling)", r->id, fc, 0.5 * fs, fs);
	if (fc < 4.0 * fs / (double)n)
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s': lowpass = %g Hz is too low for a record of %g s", r->id, fc,
				     t[n - 1] - t[0]);
	size_t pad = (size_t)ceil(3.0 * fs / fc);
	double *work = malloc((n + 2 * (pad < n ? pad : n)) * sizeof *work);
	if (!work)
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	for (size_t j = 0; j < s->ncol; j++)
		if ((int)j != cols->idx[PMM_CH_TIME])
			pmm_lowpass_zero_phase(s->col[j], n, fc, fs, work);
	free(work);
	note_add(note, notesize,
		 "zero-phase low-pass at %.4g Hz%s (2nd-order Butterworth forward and backward: gain "
		 "1/(1 + (f/fc)^4), no phase shift)", fc, auto_fc);
	if (k > 1) {
		size_t m = 0;
		for (size_t i = 0; i < n; i += (size_t)k, m++) {
			for (size_t j = 0; j < s->ncol; j++)
				s->col[j][m] = s->col[j][i];
			s->line[m] = s->line[i];
		}
		s->nrow = m;
		note_add(note, notesize, "decimated by %d: %zu of %zu samples kept (%.4g Hz)", k, m, n, fs / k);
	}
	return PMM_OK;
}

int pmm_preprocess_apply(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
			 const struct columns *cols, char *note, size_t notesize, pmm_error *err)
{
	const pmm_preprocess *pre = &r->pre;
	for (int id = 0; id < PMM_CH_COUNT; id++) {
		double *x = chan(s, cols, id), off = pre->offset[id];
		if (!x || off == 0.0)
			continue;
		for (size_t i = 0; i < s->nrow; i++)
			x[i] -= off;
		note_add(note, notesize, "offset %.6g %s subtracted from %s", off,
			 pmm_units_si(pmm_campaign_channel_quantity(id)), pmm_campaign_channel_key(id));
	}
	const double *t = chan(s, cols, PMM_CH_TIME);
	double mean[3] = {0, 0, 0};
	int zeroed = 0;
	if (pre->zero_t1 > pre->zero_t0 && t) {
		size_t n = 0, last = 0;
		for (size_t i = 0; i < s->nrow; i++)
			if (t[i] >= pre->zero_t0 && t[i] <= pre->zero_t1) {
				for (int j = 0; j < 3; j++) {
					const double *x = chan(s, cols, forces[j]);
					mean[j] += x ? x[i] : 0;
				}
				n++;
				last = i;
			}
		if (n < 2)
			return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
					     "run '%s': the zero window %g-%g s holds %zu samples (the record runs "
					     "from %g to %g s): give the seconds at rest before the run",
					     r->id, pre->zero_t0, pre->zero_t1, n, s->nrow ? t[0] : NAN,
					     s->nrow ? t[s->nrow - 1] : NAN);
		for (int j = 0; j < 3; j++)
			mean[j] /= (double)n;
		note_add(note, notesize,
			 "zero readings over %g-%g s (%zu samples) subtracted: X %.6g N, Y %.6g N, N %.6g N*m",
			 pre->zero_t0, pre->zero_t1, n, mean[0], mean[1], mean[2]);
		zeroed = 1;
		/* the window at the start is the model at rest, not the test */
		if (pre->zero_t0 <= t[0] && last + 1 < s->nrow) {
			drop_head(s, last + 1);
			note_add(note, notesize, "the %zu samples up to %g s (at rest) left out of the analysis",
				 last + 1, pre->zero_t1);
		}
	} else if (pre->zero[0]) {
		size_t n;
		int st = zero_run_means(c, r, mean, &n, err);
		if (st != PMM_OK)
			return st;
		/* the zero run saw the same offsets */
		for (int j = 0; j < 3; j++)
			mean[j] -= pre->offset[forces[j]];
		note_add(note, notesize,
			 "zero run %s (%zu samples) subtracted: X %.6g N, Y %.6g N, N %.6g N*m", pre->zero, n,
			 mean[0], mean[1], mean[2]);
		zeroed = 1;
	}
	if (zeroed)
		for (int j = 0; j < 3; j++) {
			double *x = chan(s, cols, forces[j]);
			for (size_t i = 0; x && i < s->nrow; i++)
				x[i] -= mean[j];
		}
	if (pre->dynamometer_x != 0.0) {
		double *N = chan(s, cols, PMM_CH_N);
		const double *Y = chan(s, cols, PMM_CH_Y);
		if (N && Y) {
			for (size_t i = 0; i < s->nrow; i++)
				N[i] += pre->dynamometer_x * Y[i];
			note_add(note, notesize,
				 "N moved from the dynamometer (x = %.6g m) to the origin: N = N_meas + x Y",
				 pre->dynamometer_x);
		}
	}
	return filter_and_decimate(r, s, cols, note, notesize, err);
}
