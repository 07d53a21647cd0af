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
	double c0, se_c0;   /* mean and its standard error (units of x) */
	double a[PMM_HARMONICS_MAX + 1], b[PMM_HARMONICS_MAX + 1];
	/* standard errors of a[k], b[k] in units of x: sqrt of the diagonal of
	 * s^2 (X'X)^-1, s^2 = RSS / (n - (2K+1)), referred to t0 */
	double se_a[PMM_HARMONICS_MAX + 1], se_b[PMM_HARMONICS_MAX + 1];
	double rms_residual; /* sqrt(RSS / n) of the K-harmonic fit */
	double rms_signal;   /* RMS of x about its mean */
	double higher_share; /* (sum_{k>=2} amp_k^2) / (sum_{k>=1} amp_k^2); 0 when K = 1
			      * or when every amplitude is 0 */
	double snr;          /* first-harmonic amplitude / (sqrt(2) rms_residual): the
			      * per-sample ratio; inf if the residual is exactly 0, 0 if
			      * amp_1 is exactly 0 */
	double snr_estimate; /* first-harmonic amplitude / its standard error (from the
			      * covariance of a_1, b_1): how well the fit determines it,
			      * growing with the square root of the samples; inf and 0 as snr */
} pmm_fourier;

/* Amplitude sqrt(a_k^2 + b_k^2) of harmonic k; NaN unless 1 <= k <= f->K. */
double pmm_harmonics_amplitude(const pmm_fourier *f, int k);

/* Evaluates the series, its first and its second time derivative at t
 * (any of the outputs may be NULL; all are NaN if f is NULL or f->K is out of
 * range). Harmonics above f->K are ignored. */
void pmm_harmonics_eval(const pmm_fourier *f, double t, double *x, double *dxdt,
		      double *d2xdt2);

/* The same at the phase given by its cosine and sine, c1 = cos(omega (t -
 * t0)), s1 = sin(omega (t - t0)): for callers that step the phase by
 * rotation along evenly spaced samples instead of calling cos and sin. */
void pmm_harmonics_eval_phase(const pmm_fourier *f, double c1, double s1, double *x, double *dxdt,
			    double *d2xdt2);

/* Moves the time origin to t0_new: harmonic k is rotated by the angle
 * k omega (t0_new - t0) so that the series describes the same function.
 * se_a, se_b are rotated as if a_k and b_k were uncorrelated, which is exact
 * for uniform samples over whole periods (equal, uncorrelated errors) and an
 * approximation otherwise: for exact SEs about another origin, refit with
 * that t0 (the fit rotates with the full covariance). */
void pmm_harmonics_shift(pmm_fourier *f, double t0_new);

/* Fits nch channels x[c][i], i in [0, n), sharing times t[i], with K
 * harmonics of omega about the origin t0. out[c] receives each fit.
 * t may be in any order and unevenly spaced; the phases are computed about
 * the mid time (t[0] + t[n-1]) / 2 internally and the results rotated to t0.
 * Returns PMM_OK; PMM_EINVAL for bad arguments (NULL pointers, nch = 0,
 * n < 2K+2, K out of range, omega <= 0, non-finite omega, t0, t or x, or
 * values so large that their squares overflow); PMM_ESINGULAR when the samples
 * cannot separate the harmonics: the Jacobi-scaled normal matrix is not
 * positive definite or its reciprocal 1-norm condition number is below 1e-10
 * (for K = 3 a window of 0.1 period fails and 0.2 passes; for K = 1 a twentieth of a
 * period still passes). On error the contents of out[] are unspecified (it is
 * used as workspace). Uses no heap memory (O(K^2) stack); makes two passes
 * over the data; does not use GSL. See docs/harmonic-fit.md. */
int pmm_harmonics_fit(const double *t, size_t n, const double *const *x,
		     size_t nch, double omega, double t0, int K,
		     pmm_fourier *out);

/* Estimates the fundamental frequency of x (a motion channel) near omega0 by
 * minimising the residual of a K-harmonic fit over omega in
 * [omega0 (1 - rel_range), omega0 (1 + rel_range)]: a coarse scan (step 1/8 of
 * the RSS side-lobe width 2 pi / (t[n-1] - t[0])) then Brent's method to a
 * relative accuracy of 1e-10. Records longer than 64 periods are searched in
 * stages (a centred 16-period window first, then windows 4 times longer that
 * refine it) so that the cost stays O(n). t must be strictly increasing.
 * Keep rel_range well below 1/2: for K >= 2 a fit at omega / 2 also reproduces
 * a signal at omega. Returns PMM_OK; PMM_EINVAL (bad arguments, 0 < rel_range
 * < 1 required, non-finite data); PMM_EFAILED when the minimum sits on an end
 * of the range (a range that excludes the true frequency by more than the
 * main lobe may still hold a side-lobe minimum inside: check the fit's snr);
 * PMM_ESINGULAR from the fits. */
int pmm_harmonics_estimate_omega(const double *t, size_t n, const double *x,
				double omega0, double rel_range, int K,
				double *omega);

/* Chooses the analysis window: skips the first skip_periods periods (a start-up
 * transient) counted from t[0] and, if whole_periods is non-zero, keeps the
 * largest whole number of periods after that. Outputs the index range
 * [*i0, *i1) and the number of periods it spans. With P = 2 pi / omega and
 * each sample standing for the step to the next one (the last sample for a
 * step as long as the one before it, so the data end at
 * E = t[n-1] + (t[n-1] - t[n-2])):
 *   i0 = first index with t[i0] >= t[0] + skip_periods P;
 *   whole_periods: N = the largest integer with t[i0] + N P <= E, and the
 *     window holds exactly the samples with t[i0] <= t < t[i0] + N P, i.e.
 *     t[i1-1] < t[i0] + N P <= t[i1] (or i1 = n); *periods = N. Uniform
 *     samples with P an integer number of steps thus give M = N P / dt
 *     samples, the DFT's whole-period window;
 *   otherwise: i1 = n and *periods = m h / P with m = n - i0 samples and
 *     h = (t[n-1] - t[i0]) / (m - 1) their mean step.
 * Comparisons allow 1e-6 of a mean step for the rounding of t = i dt.
 * Returns PMM_OK; PMM_EINVAL for bad arguments (t not finite and strictly
 * increasing, n < 2, omega <= 0, skip_periods < 0 or not finite, K out of
 * range); PMM_EDATA when less than one period (or fewer than 2K+2 samples)
 * remains. */
int pmm_harmonics_window(const double *t, size_t n, double omega,
			double skip_periods, int whole_periods, int K,
			size_t *i0, size_t *i1, double *periods);

#endif
