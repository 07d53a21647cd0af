/* Private: the checks of a run's channels against its mode and against
 * themselves (lib/analysis_quality.c), called by the run analysis
 * (lib/analysis.c). docs/harmonics.md states every rule and threshold.
 *
 * - Contradictions of the mode (errors, PMM_EDATA): a rudder angle in a
 *   steady run whose mode identifies no rudder term (static drift: mode G is
 *   static drift and rudder), a yaw rate in a steady run whose mode
 *   identifies no yaw-rate term (mode H is the rotating arm), a sway or yaw
 *   rate channel that oscillates in a steady run.
 * - Broken channels (flags): a spike in a force channel or in the rudder
 *   channel (robust outlier test on the residuals), a dead or frozen force
 *   channel where the mode predicts a force, a statistic that is not finite. */
#ifndef PMM_ANALYSIS_QUALITY_H
#define PMM_ANALYSIS_QUALITY_H

#include <pmm/analysis.h>

#include "runread.h"

#pragma GCC visibility push(hidden)

/* The k-th smallest of x[0..n) (x is reordered): Hoare's selection, O(n)
 * on average. */
double pmm_nth_smallest(double *x, size_t n, size_t k);

/* The statistics of a channel over a window of samples. */
struct pmm_stats {
	double mean, sd;     /* sd with n - 1 */
	double t_mean;       /* mean time of the window */
	double slope;        /* least-squares slope, units of x per second */
	double trend;        /* the change of that line over the window */
	double se_trend;     /* its standard error, from the scatter about the line */
};

/* The statistics of x over [i0, i1) against the times t. */
struct pmm_stats pmm_window_stats(const double *t, const double *x, size_t i0, size_t i1);

/* A sample is a spike when its residual lies more than PMM_SPIKE_LIMIT
 * robust standard deviations (1.4826 times the median absolute deviation of
 * the residuals) from their median. */
#define PMM_SPIKE_LIMIT 10.0

/* The outcome of the spike test on one channel. */
typedef struct pmm_spike {
	int found;       /* the worst residual exceeds the limit */
	size_t at;       /* index of the worst residual */
	double dev;      /* its distance from the median residual (units of the channel) */
	double scale;    /* the robust sd the limit is counted in (floored, see the .c) */
} pmm_spike;

/* The spike test on residuals e[0..n) of a channel whose raw samples are
 * x[0..n) (they give the resolution floor). PMM_OK or PMM_ENOMEM. */
int pmm_quality_spike(const double *x, const double *e, size_t n, pmm_spike *out);

/* Contradictions of a steady mode in the window [i0, i1) of s: PMM_OK, or
 * PMM_EDATA with err naming the channel, the value and the mode to use.
 * With a perturbation p (may be NULL) the means are judged as logged, with
 * its gains and offsets taken off: an uncertainty's error laid on a reading
 * is not a contradiction of the mode. */
int pmm_quality_steady_mode(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
			    const struct columns *cols, size_t i0, size_t i1, double U,
			    const pmm_run_perturbation *p, pmm_error *err);

/* The nominal values of the runs list that contradict the mode (a rudder
 * angle given for a static drift run): PMM_OK or PMM_EDATA. */
int pmm_quality_nominal(const pmm_run *r, pmm_error *err);

/* The checks of the force channels (X, Y, N) and the rudder channel of s
 * over [i0, i1): spikes, dead or frozen channels. fit (NULL for a steady
 * run) holds the harmonic fits of X, Y, N (SI, as fitted, before any shift
 * of origin) at the times tf[0..i1-i0) (NULL: the log's own times); a steady
 * channel's residuals are taken about its least-squares line. Sets
 * res->flags and appends the reasons to res->quality. PMM_OK or PMM_ENOMEM. */
int pmm_quality_channels(const pmm_campaign *c, const pmm_run *r, const pmm_series *s,
			 const struct columns *cols, size_t i0, size_t i1, const pmm_fourier fit[3],
			 const double *tf, pmm_run_result *res);

/* Flags PMM_FLAG_NONFINITE when a statistic of X', Y' or N' (a standard
 * deviation, a standard error, a harmonic, a signal-to-noise ratio of a
 * dynamic run) is not finite, and says which. */
void pmm_quality_finite(pmm_run_result *res);

#pragma GCC visibility pop

#endif
