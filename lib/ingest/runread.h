/* Private: reading one run's channels in SI and checking its time base,
 * shared by the analysis (lib/analysis.c) and the dry run (lib/check.c). */
#ifndef PMM_RUNREAD_H
#define PMM_RUNREAD_H

#include <pmm/campaign.h>
#include <pmm/series.h>

#pragma GCC visibility push(hidden)

struct columns {
	int idx[PMM_CH_COUNT];          /* column index in the series, or -1 */
	double factor[PMM_CH_COUNT];    /* raw * factor = SI */
};

/* Reads the header of r's log, resolves the channels (lib/channelmap.c),
 * reads the columns found, once each, converts them to SI and sums the
 * derived channels from their gauges; then applies the preprocessing
 * (pmm_preprocess_apply). note (may be NULL) receives the notes of both. */
int pmm_run_read_channels(const pmm_campaign *c, const pmm_run *r, pmm_series **s,
			  struct columns *cols, char *note, size_t notesize, pmm_error *err);

/* pmm_run_read_channels without the preprocessing (for a zero run). */
int pmm_run_read_raw(const pmm_campaign *c, const pmm_run *r, pmm_series **s, struct columns *cols,
		     char *note, size_t notesize, pmm_error *err);

/* Offsets, zero readings (r->pre.zero_window or the zero run's means of X,
 * Y, N), moment transfer N += x Y, in place on the channels of s; a zero
 * window at the start of the record is removed from s (the model was at
 * rest). Appends to note what was subtracted. */
int pmm_preprocess_apply(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
			 const struct columns *cols, char *note, size_t notesize, pmm_error *err);

/* x[0..n), evenly sampled at fs, through a second-order Butterworth
 * low-pass (cut-off fc) forward and backward: zero phase, gain
 * 1/(1 + (tan(pi f/fs) / tan(pi fc/fs))^4). work holds n + 2 ceil(3 fs/fc)
 * doubles (or 3n). */
void pmm_lowpass_zero_phase(double *x, size_t n, double fc, double fs, double *work);

/* Checks that the time stamps t of s increase without gaps larger than
 * max_step_ratio times the median step; *jitter = max |dt - median| / median,
 * *median_step (may be NULL) the median step. */
int pmm_run_check_time(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
		       const double *t, double *jitter, double *median_step, pmm_error *err);


#pragma GCC visibility pop

#endif
