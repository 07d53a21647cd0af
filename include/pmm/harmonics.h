/* pmm/harmonics.h: least-squares Fourier analysis of PMM channels.
 *
 * A channel x(t) sampled at times t_i (any spacing) is fitted by
 *     x(t) = c0 + sum_{k=1..K} [ a_k cos(k w (t - t0)) + b_k sin(k w (t - t0)) ]
 * by linear least squares (not an FFT), so windows need not hold whole periods
 * and sampling need not be uniform. Several channels sharing one time base are
 * fitted in one pass. The fundamental frequency w can be estimated from a
 * measured motion channel by minimising the residual of its fit over w.
 *
 * In-phase / out-of-phase naming (the paper's eqs. 2-3) is applied by the
 * caller (lib/analysis), which chooses t0 so that the measured motion is a pure
 * sine (sway) or a pure cosine (yaw); this module only fits and rotates. */
#ifndef PMM_HARMONICS_H
#define PMM_HARMONICS_H

#include <stddef.h>

/* Highest harmonic order that may be fitted. */
#define PMM_HARMONICS_MAX 8

/* The fit of one channel. Index k of a, b, se_a, se_b is harmonic k; index 0
 * is unused (the mean is c0). */
typedef struct pmm_fourier {
	int K;              /* harmonics fitted, 1..PMM_HARMONICS_MAX */
	double omega;       /* fundamental angular frequency, rad/s */
	double t0;          /* time origin of the phases, s */
	size_t n;           /* samples used */
	double c0, se_c0;   /* mean and its standard error */
	double a[PMM_HARMONICS_MAX + 1], b[PMM_HARMONICS_MAX + 1];
	double se_a[PMM_HARMONICS_MAX + 1], se_b[PMM_HARMONICS_MAX + 1];
	double rms_residual; /* sqrt(RSS / n) of the K-harmonic fit */
	double rms_signal;   /* RMS of x about its mean */
	double higher_share; /* (sum_{k>=2} amp_k^2) / (sum_{k>=1} amp_k^2); 0 when K = 1 */
	double snr;          /* first-harmonic amplitude / (sqrt(2) rms_residual); inf if exact */
} pmm_fourier;

/* Amplitude sqrt(a_k^2 + b_k^2) of harmonic k. */
double pmm_fourier_amplitude(const pmm_fourier *f, int k);

/* Evaluates the series, its first and its second time derivative at t
 * (any of the outputs may be NULL). */
void pmm_fourier_eval(const pmm_fourier *f, double t, double *x, double *dxdt,
		      double *d2xdt2);

/* Moves the time origin to t0_new: coefficients are rotated so that the
 * series describes the same function. */
void pmm_fourier_shift(pmm_fourier *f, double t0_new);

/* Fits nch channels x[c][i], i in [0, n), sharing times t[i], with K
 * harmonics of omega about the origin t0. out[c] receives each fit.
 * Returns PMM_OK; PMM_EINVAL for bad arguments (n < 2K+2, K out of range,
 * omega <= 0, non-finite input); PMM_ESINGULAR when the samples cannot
 * separate the harmonics (window far shorter than a period). Allocates only
 * O(K^2) memory; makes two passes over the data. */
int pmm_harmonic_fit(const double *t, size_t n, const double *const *x,
		     size_t nch, double omega, double t0, int K,
		     pmm_fourier *out);

/* Estimates the fundamental frequency of x (a motion channel) near omega0 by
 * minimising the residual of a K-harmonic fit over omega in
 * [omega0 (1 - rel_range), omega0 (1 + rel_range)]: a coarse scan then a
 * bracketed refinement to a relative accuracy of about 1e-9.
 * Returns PMM_OK or PMM_EFAILED (no minimum inside the range) / PMM_EINVAL. */
int pmm_harmonic_estimate_omega(const double *t, size_t n, const double *x,
				double omega0, double rel_range, int K,
				double *omega);

/* Chooses the analysis window: skips the first skip_periods periods (a start-up
 * transient) counted from t[0] and, if whole_periods is non-zero, keeps the
 * largest whole number of periods after that. Outputs the index range
 * [*i0, *i1) and the number of periods it spans. Returns PMM_OK or PMM_EDATA
 * when less than one period (or fewer than 2K+2 samples) remains. */
int pmm_harmonic_window(const double *t, size_t n, double omega,
			double skip_periods, int whole_periods, int K,
			size_t *i0, size_t *i1, double *periods);

#endif
