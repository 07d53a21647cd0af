/* Unit tests of the harmonic analysis (lib/harmonics.c, docs/harmonic-fit.md).
 * Every expected value is known independently of the code under test: the
 * coefficients an analytic signal was built from, a DFT computed here over a
 * whole-period window, the textbook standard errors sigma sqrt(2/n) and
 * sigma / sqrt(n) of a uniformly sampled whole-period fit, a Monte-Carlo
 * spread, the Cramer-Rao bound of a frequency estimate, or a window rule
 * stated as inequalities on the sample times. Noise comes from a seeded
 * xorshift64* generator with Box-Muller, so every run draws the same numbers. */
#include "check.h"

#include <pmm/error.h>
#include <pmm/harmonics.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559
#define M_PI_TEST 3.1415926535897932384626433832795

/* ---- deterministic noise --------------------------------------------------- */

typedef struct rng {
	uint64_t s;
} rng;

static double rng_uniform(rng *r) /* in (0, 1) */
{
	r->s ^= r->s >> 12;
	r->s ^= r->s << 25;
	r->s ^= r->s >> 27;
	uint64_t v = r->s * 0x2545F4914F6CDD1Dull;
	return ((double)(v >> 11) + 0.5) * 0x1p-53;
}

static double rng_gauss(rng *r)
{
	double u = rng_uniform(r), v = rng_uniform(r);
	return sqrt(-2.0 * log(u)) * cos(TWO_PI * v);
}

/* ---- analytic signals ------------------------------------------------------ */

typedef struct signal {
	double c0, omega, t0;
	int K;
	double a[PMM_HARMONICS_MAX + 1], b[PMM_HARMONICS_MAX + 1];
} signal;

static double signal_at(const signal *s, double t)
{
	double v = s->c0;
	for (int k = 1; k <= s->K; k++) {
		double th = k * s->omega * (t - s->t0);
		v += s->a[k] * cos(th) + s->b[k] * sin(th);
	}
	return v;
}

/* The reference signal: mean and harmonics 1..3 of known amplitude and phase. */
static signal signal_ref(double omega, double t0)
{
	signal s = {.c0 = 1.25, .omega = omega, .t0 = t0, .K = 3};
	s.a[1] = 0.8; s.b[1] = 0.4;
	s.a[2] = -0.3; s.b[2] = 0.2;
	s.a[3] = 0.05; s.b[3] = -0.07;
	return s;
}

static void sample(const signal *s, const double *t, size_t n, double sigma,
		   rng *r, double *x)
{
	for (size_t i = 0; i < n; i++)
		x[i] = signal_at(s, t[i]) + (sigma > 0.0 ? sigma * rng_gauss(r) : 0.0);
}

static void times_uniform(double *t, size_t n, double start, double dt)
{
	for (size_t i = 0; i < n; i++)
		t[i] = start + dt * (double)i;
}

/* Each time moved by up to +-40 % of a step: still increasing. */
static void times_jittered(double *t, size_t n, double start, double dt, rng *r)
{
	for (size_t i = 0; i < n; i++)
		t[i] = start + dt * ((double)i + 0.8 * (rng_uniform(r) - 0.5));
}

static int fit1(const double *t, size_t n, const double *x, double omega,
		double t0, int K, pmm_fourier *f)
{
	const double *xs[1] = {x};
	return pmm_harmonics_fit(t, n, xs, 1, omega, t0, K, f);
}

static void check_coefs(const pmm_fourier *f, const signal *s, double tol)
{
	CHECK_NEAR(f->c0, s->c0, tol);
	for (int k = 1; k <= f->K; k++) {
		double a = k <= s->K ? s->a[k] : 0.0, b = k <= s->K ? s->b[k] : 0.0;
		CHECK_NEAR(f->a[k], a, tol);
		CHECK_NEAR(f->b[k], b, tol);
	}
}

/* The share of harmonics >= 2 in the total harmonic power of s. */
static double signal_higher_share(const signal *s)
{
	double all = 0.0, first = s->a[1] * s->a[1] + s->b[1] * s->b[1];
	for (int k = 1; k <= s->K; k++)
		all += s->a[k] * s->a[k] + s->b[k] * s->b[k];
	return (all - first) / all;
}

enum { NBIG = 20000, HARM_P_TEST = 2 * PMM_HARMONICS_MAX + 1 };
static double T[NBIG], X[NBIG], X2[NBIG], X3[NBIG];

/* ---- exact recovery -------------------------------------------------------- */

/* Ten whole periods, uniform: the fit returns the generating coefficients,
 * referred to an origin t0 outside the window. For whole periods the RMS about
 * the mean is sqrt(sum amp_k^2 / 2) (Parseval). */
static void test_exact_whole_periods(void)
{
	const double P = 1.6, omega = TWO_PI / P;
	const size_t n = 1600; /* 160 samples per period */
	signal s = signal_ref(omega, 0.7);
	times_uniform(T, n, 3.0, 0.01);
	sample(&s, T, n, 0.0, NULL, X);
	pmm_fourier f;
	CHECK(fit1(T, n, X, omega, 0.7, 3, &f) == PMM_OK, "fit");
	check_coefs(&f, &s, 1e-12);
	CHECK(f.K == 3 && f.n == n, "K %d n %zu", f.K, f.n);
	CHECK(f.omega == omega && f.t0 == 0.7, "omega, t0 echoed");
	CHECK(f.rms_residual < 1e-13, "rms_residual %g", f.rms_residual);
	CHECK(f.se_a[1] < 1e-13 && f.se_c0 < 1e-13, "se of an exact fit %g", f.se_a[1]);
	CHECK(f.snr > 1e12, "snr %g", f.snr);
	double p2 = 0.0;
	for (int k = 1; k <= 3; k++)
		p2 += s.a[k] * s.a[k] + s.b[k] * s.b[k];
	CHECK_REL(f.rms_signal, sqrt(p2 / 2.0), 1e-12);
	CHECK_REL(f.higher_share, signal_higher_share(&s), 1e-12);
	CHECK_REL(pmm_harmonics_amplitude(&f, 2), hypot(0.3, 0.2), 1e-12);
}

/* 7.37 periods: no orthogonality to lean on, still exact. */
static void test_exact_fractional_periods(void)
{
	const double P = 2.3, omega = TWO_PI / P;
	const size_t n = (size_t)(7.37 * P / 0.02);
	signal s = signal_ref(omega, -4.0);
	times_uniform(T, n, 10.0, 0.02);
	sample(&s, T, n, 0.0, NULL, X);
	pmm_fourier f;
	CHECK(fit1(T, n, X, omega, -4.0, 3, &f) == PMM_OK, "fit");
	check_coefs(&f, &s, 1e-11);
	CHECK_REL(f.higher_share, signal_higher_share(&s), 1e-10);
	/* Fitting more harmonics than the signal holds gives zeros for them. */
	CHECK(fit1(T, n, X, omega, -4.0, 6, &f) == PMM_OK, "fit K=6");
	check_coefs(&f, &s, 1e-10);
}

/* Jittered (non-uniform) sampling over 5.6 periods. */
static void test_exact_jittered(void)
{
	rng r = {12345};
	const double omega = 0.9;
	const size_t n = 1500;
	const double dt = 5.6 * TWO_PI / omega / (double)n;
	signal s = signal_ref(omega, 2.0);
	times_jittered(T, n, 1.0, dt, &r);
	sample(&s, T, n, 0.0, NULL, X);
	pmm_fourier f;
	CHECK(fit1(T, n, X, omega, 2.0, 3, &f) == PMM_OK, "fit");
	check_coefs(&f, &s, 1e-11);
}

/* Three channels in one call, one of them a 1 N oscillation on a 1e4 N
 * mean (the resistance of a fast model): each matches its own generator. */
static void test_multichannel(void)
{
	rng r = {777};
	const double omega = 1.1;
	const size_t n = 3000;
	times_jittered(T, n, 0.0, 0.013, &r);
	signal s1 = signal_ref(omega, 5.0);
	signal s2 = {.c0 = 1e4, .omega = omega, .t0 = 5.0, .K = 1};
	s2.a[1] = 1.0; s2.b[1] = -2.0;
	signal s3 = {.c0 = -3.0, .omega = omega, .t0 = 5.0, .K = 2};
	s3.a[2] = 0.5;
	sample(&s1, T, n, 0.0, NULL, X);
	sample(&s2, T, n, 0.0, NULL, X2);
	sample(&s3, T, n, 0.0, NULL, X3);
	const double *xs[3] = {X, X2, X3};
	pmm_fourier f[3];
	CHECK(pmm_harmonics_fit(T, n, xs, 3, omega, 5.0, 3, f) == PMM_OK, "fit");
	check_coefs(&f[0], &s1, 1e-11);
	check_coefs(&f[1], &s2, 1e-9); /* 1e4 mean: rounding ~ eps * 1e4 */
	check_coefs(&f[2], &s3, 1e-11);
	CHECK(f[2].higher_share > 1.0 - 1e-12, "pure second harmonic: share %g", f[2].higher_share);
}

/* ---- whole-period windows and the DFT ---------------------------------------- */

/* A signal with an unmodelled 5th harmonic, on a window chosen by
 * pmm_harmonics_window: uniform whole periods make the basis orthogonal, so
 * the fit equals the DFT computed here and harmonics 1..3 are exact, and
 * the residual is exactly the 5th harmonic (RMS amp5 / sqrt 2). On 7.37
 * periods the 5th harmonic leaks, which shows that the window matters. */
static void test_whole_window_dft(void)
{
	rng r = {99};
	const double P = 1.25, omega = TWO_PI / P, dt = 0.01; /* 125 samples per period */
	const size_t n = 1400;
	signal s = signal_ref(omega, 0.0);
	s.K = 5;
	s.a[5] = 0.3; s.b[5] = 0.1;
	times_uniform(T, n, 0.0, dt);
	sample(&s, T, n, 0.0, NULL, X);
	size_t i0, i1;
	double periods;
	CHECK(pmm_harmonics_window(T, n, omega, 0.5, 1, 3, &i0, &i1, &periods) == PMM_OK, "window");
	CHECK(periods == 10.0 && i1 - i0 == 1250, "periods %g samples %zu", periods, i1 - i0);
	pmm_fourier f;
	CHECK(fit1(T + i0, i1 - i0, X + i0, omega, 0.0, 3, &f) == PMM_OK, "fit");
	signal s3 = s;
	s3.K = 3;
	check_coefs(&f, &s3, 1e-12);
	CHECK_REL(f.rms_residual, hypot(0.3, 0.1) / sqrt(2.0), 1e-10);

	/* With noise the harmonics are no longer exact but still equal the DFT. */
	sample(&s, T, n, 0.2, &r, X);
	CHECK(fit1(T + i0, i1 - i0, X + i0, omega, 0.0, 3, &f) == PMM_OK, "fit noisy");
	size_t m = i1 - i0;
	double c0 = 0.0;
	for (size_t i = i0; i < i1; i++)
		c0 += X[i] / (double)m;
	CHECK_NEAR(f.c0, c0, 1e-12);
	for (int k = 1; k <= 3; k++) {
		double re = 0.0, im = 0.0;
		for (size_t i = i0; i < i1; i++) {
			re += X[i] * cos(k * omega * T[i]);
			im += X[i] * sin(k * omega * T[i]);
		}
		CHECK_NEAR(f.a[k], 2.0 * re / (double)m, 1e-12);
		CHECK_NEAR(f.b[k], 2.0 * im / (double)m, 1e-12);
	}

	sample(&s, T, n, 0.0, NULL, X);
	size_t nf = (size_t)(7.37 * P / dt);
	CHECK(fit1(T, nf, X, omega, 0.0, 3, &f) == PMM_OK, "fit fractional");
	CHECK(fabs(f.a[1] - s.a[1]) + fabs(f.b[1] - s.b[1]) > 1e-5,
	      "leakage expected: a1 %g b1 %g", f.a[1], f.b[1]);
}

/* ---- noise and standard errors ----------------------------------------------- */

/* White noise sigma on 50 whole periods, uniform, n = 10000, K = 2. Here
 * X'X = n diag(1, 1/2, ..., 1/2), so the standard error is sigma / sqrt(n)
 * for c0 and sigma sqrt(2 / n) for every a_k, b_k. Each estimate must lie
 * within 5 of these (a 1 in 1.7 million event per check), each reported SE
 * within 20 % of its theoretical value (s^2 has 9995 degrees of freedom, so
 * s is within 0.7 % at one sigma), rms_residual within 5 % of sigma and the
 * snr within 5 % of amp1 / (sqrt 2 sigma); the amplitude's standard error
 * is sigma sqrt(2 / n) too (equal, uncorrelated a_1, b_1), so snr_estimate
 * is within 5 % of amp1 / (sigma sqrt(2 / n)) = snr sqrt(n). */
static void test_noise_standard_errors(void)
{
	rng r = {2024};
	const double P = 2.0, omega = TWO_PI / P, sigma = 0.1;
	const size_t n = 10000;
	signal s = {.c0 = 0.5, .omega = omega, .t0 = 0.0, .K = 2};
	s.a[1] = 1.0; s.b[1] = -0.5; s.a[2] = 0.1; s.b[2] = 0.05;
	times_uniform(T, n, 0.0, 0.01);
	sample(&s, T, n, sigma, &r, X);
	pmm_fourier f;
	CHECK(fit1(T, n, X, omega, 0.0, 2, &f) == PMM_OK, "fit");
	const double se_c = sigma / sqrt((double)n), se_ab = sigma * sqrt(2.0 / (double)n);
	CHECK_NEAR(f.c0, s.c0, 5.0 * se_c);
	CHECK_REL(f.se_c0, se_c, 0.2);
	for (int k = 1; k <= 2; k++) {
		CHECK_NEAR(f.a[k], s.a[k], 5.0 * se_ab);
		CHECK_NEAR(f.b[k], s.b[k], 5.0 * se_ab);
		CHECK_REL(f.se_a[k], se_ab, 0.2);
		CHECK_REL(f.se_b[k], se_ab, 0.2);
	}
	CHECK_REL(f.rms_residual, sigma, 0.05);
	CHECK_REL(f.snr, hypot(1.0, 0.5) / (sqrt(2.0) * sigma), 0.05);
	CHECK_REL(f.snr_estimate, hypot(1.0, 0.5) / se_ab, 0.05);
}

/* Reported SEs against the spread of independent repetitions, on awkward
 * windows: jittered, not whole periods, origin t0 at a phase of 3 pi / 4 of
 * the fundamental from the window's middle so that the rotation to t0 matters
 * (var a != var b there), sampling crowded to one side (a and b correlate),
 * and one with only 5 degrees of freedom so that n - (2K+1) matters. The
 * root-mean-square reported SE (E s^2 = sigma^2 for any degrees of freedom)
 * must be within 10 % of the sample standard deviation of the estimates over
 * 2000 trials, whose own relative spread is 1 / sqrt(2 * 2000) = 1.6 % (so
 * 10 % is six of those, while dropping the a-b covariance from the rotation
 * or using n - 1 degrees of freedom fails); the mean estimate must be within
 * 5 standard errors of the mean of the truth. */
static void se_monte_carlo(size_t n, double periods, int K, int trials, uint64_t seed,
			   int warp)
{
	rng r = {seed};
	const double omega = 1.7, sigma = 0.2;
	const double dt = periods * TWO_PI / omega / (double)n;
	const int p = 2 * K + 1;
	times_jittered(T, n, 10.0, dt, &r);
	if (warp) { /* samples crowded towards the start: no symmetry about the middle */
		const double a = T[0], len = T[n - 1] - T[0];
		for (size_t i = 0; i < n; i++)
			T[i] = a + len * pow((T[i] - a) / len, 2.5);
	}
	const double t0 = 0.5 * (T[0] + T[n - 1]) - 0.75 * M_PI_TEST / omega;
	signal s = signal_ref(omega, t0);
	s.K = K;
	double sum[HARM_P_TEST] = {0}, sum2[HARM_P_TEST] = {0}, se2[HARM_P_TEST] = {0};
	double truth[HARM_P_TEST] = {s.c0};
	for (int k = 1; k <= K; k++) {
		truth[2 * k - 1] = s.a[k];
		truth[2 * k] = s.b[k];
	}
	for (int it = 0; it < trials; it++) {
		sample(&s, T, n, sigma, &r, X);
		pmm_fourier f;
		if (fit1(T, n, X, omega, t0, K, &f) != PMM_OK) {
			CHECK(0, "fit failed in trial %d", it);
			return;
		}
		double v[HARM_P_TEST] = {f.c0}, e[HARM_P_TEST] = {f.se_c0};
		for (int k = 1; k <= K; k++) {
			v[2 * k - 1] = f.a[k];
			v[2 * k] = f.b[k];
			e[2 * k - 1] = f.se_a[k];
			e[2 * k] = f.se_b[k];
		}
		for (int j = 0; j < p; j++) {
			sum[j] += v[j];
			sum2[j] += v[j] * v[j];
			se2[j] += e[j] * e[j] / trials;
		}
	}
	for (int j = 0; j < p; j++) {
		double mean = sum[j] / trials;
		double sd = sqrt((sum2[j] - trials * mean * mean) / (trials - 1));
		CHECK(fabs(sqrt(se2[j]) / sd - 1.0) <= 0.1,
		      "n %zu periods %g K %d coef %d: rms se %g, spread %g", n, periods, K, j,
		      sqrt(se2[j]), sd);
		CHECK_NEAR(mean, truth[j], 5.0 * sd / sqrt((double)trials));
	}
}

static void test_se_monte_carlo(void)
{
	se_monte_carlo(500, 2.3, 2, 2000, 31337, 0);
	se_monte_carlo(300, 0.7, 1, 2000, 4711, 0);
	se_monte_carlo(300, 0.8, 1, 2000, 4712, 1);
	se_monte_carlo(400, 1.6, 2, 2000, 4713, 1);
	se_monte_carlo(12, 1.3, 3, 2000, 1234567, 0); /* 5 degrees of freedom */
}

/* A constant: every harmonic is exactly zero, the residual exactly zero, and
 * by the documented convention snr = 0 (no first harmonic) and the share 0. */
static void test_constant_channel(void)
{
	const size_t n = 200;
	times_uniform(T, n, 0.0, 0.05);
	for (size_t i = 0; i < n; i++)
		X[i] = 3.0;
	pmm_fourier f;
	CHECK(fit1(T, n, X, 1.0, 0.0, 2, &f) == PMM_OK, "fit");
	CHECK(f.c0 == 3.0 && f.a[1] == 0.0 && f.b[2] == 0.0, "c0 %g a1 %g", f.c0, f.a[1]);
	CHECK(f.rms_residual == 0.0 && f.rms_signal == 0.0, "rms %g", f.rms_residual);
	CHECK(f.snr == 0.0 && f.higher_share == 0.0, "snr %g share %g", f.snr, f.higher_share);
	CHECK(f.se_c0 == 0.0, "se_c0 %g", f.se_c0);
}

/* ---- evaluation and shift ------------------------------------------------------ */

static pmm_fourier fourier_example(void)
{
	pmm_fourier f;
	memset(&f, 0, sizeof f);
	f.K = 3;
	f.omega = 1.3;
	f.t0 = 0.4;
	f.c0 = -0.7;
	f.a[1] = 1.1; f.b[1] = -0.6;
	f.a[2] = 0.25; f.b[2] = 0.4;
	f.a[3] = -0.05; f.b[3] = 0.12;
	f.se_a[1] = f.se_b[1] = 0.01;
	f.se_a[2] = f.se_b[2] = 0.02;
	f.se_a[3] = f.se_b[3] = 0.03;
	return f;
}

/* x, x', x'' against the term-by-term derivative of the series. */
static void test_eval(void)
{
	pmm_fourier f = fourier_example();
	const double ts[] = {-3.0, 0.4, 1.234, 17.5};
	for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++) {
		double x0 = f.c0, x1 = 0.0, x2 = 0.0;
		for (int k = 1; k <= 3; k++) {
			double w = k * f.omega, th = w * (ts[i] - f.t0);
			x0 += f.a[k] * cos(th) + f.b[k] * sin(th);
			x1 += w * (-f.a[k] * sin(th) + f.b[k] * cos(th));
			x2 += -w * w * (f.a[k] * cos(th) + f.b[k] * sin(th));
		}
		double v, d1, d2;
		pmm_harmonics_eval(&f, ts[i], &v, &d1, &d2);
		CHECK_NEAR(v, x0, 1e-13);
		CHECK_NEAR(d1, x1, 1e-13);
		CHECK_NEAR(d2, x2, 1e-12);
		double only;
		pmm_harmonics_eval(&f, ts[i], NULL, &only, NULL);
		CHECK_NEAR(only, x1, 1e-13);
	}
	CHECK(isnan(pmm_harmonics_amplitude(&f, 0)) && isnan(pmm_harmonics_amplitude(&f, 4)),
	      "amplitude outside 1..K is NaN");
}

static void test_shift(void)
{
	/* A quarter period turns cos into -sin for harmonic 1, and harmonic 2
	 * (half a turn) changes sign: cos(w(t - t0)) = -sin(w(t - t0 - P/4)). */
	pmm_fourier f;
	memset(&f, 0, sizeof f);
	f.K = 2;
	f.omega = 2.0;
	f.a[1] = 1.0;
	f.a[2] = 1.0;
	f.se_a[1] = 0.1;
	f.se_b[1] = 0.3;
	pmm_harmonics_shift(&f, 0.25 * TWO_PI / 2.0);
	CHECK_NEAR(f.a[1], 0.0, 1e-15);
	CHECK_NEAR(f.b[1], -1.0, 1e-15);
	CHECK_NEAR(f.a[2], -1.0, 1e-15);
	CHECK_NEAR(f.b[2], 0.0, 1e-15);
	CHECK_NEAR(f.se_a[1], 0.3, 1e-15); /* the a and b errors swap roles */
	CHECK_NEAR(f.se_b[1], 0.1, 1e-15);

	/* The same function after a shift, and back again. */
	pmm_fourier g = fourier_example(), h = g;
	pmm_harmonics_shift(&h, 7.77);
	CHECK(h.t0 == 7.77, "t0 moved");
	for (double t = -2.0; t < 9.0; t += 1.37) {
		double vg, vh;
		pmm_harmonics_eval(&g, t, &vg, NULL, NULL);
		pmm_harmonics_eval(&h, t, &vh, NULL, NULL);
		CHECK_NEAR(vh, vg, 1e-13);
	}
	CHECK_REL(h.se_a[2], g.se_a[2], 1e-14); /* equal a, b errors: invariant */
	pmm_harmonics_shift(&h, g.t0);
	for (int k = 1; k <= 3; k++) {
		CHECK_NEAR(h.a[k], g.a[k], 1e-14);
		CHECK_NEAR(h.b[k], g.b[k], 1e-14);
	}

	/* Fitting about t1 equals fitting about t0 and shifting to t1. */
	const double omega = 0.8;
	const size_t n = 900;
	signal s = signal_ref(omega, 0.0);
	times_uniform(T, n, 0.0, 0.05);
	sample(&s, T, n, 0.0, NULL, X);
	pmm_fourier f0, f1;
	CHECK(fit1(T, n, X, omega, 0.0, 3, &f0) == PMM_OK, "fit t0");
	CHECK(fit1(T, n, X, omega, 12.3, 3, &f1) == PMM_OK, "fit t1");
	pmm_harmonics_shift(&f0, 12.3);
	for (int k = 1; k <= 3; k++) {
		CHECK_NEAR(f0.a[k], f1.a[k], 1e-12);
		CHECK_NEAR(f0.b[k], f1.b[k], 1e-12);
	}
}

/* ---- the window -------------------------------------------------------------------- */

static void check_window(const double *t, size_t n, double omega, double skip,
			 int whole, int K, int rc_want, size_t i0_want,
			 size_t i1_want, double periods_want)
{
	size_t i0 = 12345, i1 = 12345;
	double periods = -1.0;
	int rc = pmm_harmonics_window(t, n, omega, skip, whole, K, &i0, &i1, &periods);
	CHECK(rc == rc_want, "rc %d want %d (skip %g whole %d K %d)", rc, rc_want, skip, whole, K);
	if (rc == PMM_OK && rc_want == PMM_OK) {
		CHECK(i0 == i0_want && i1 == i1_want, "[%zu, %zu) want [%zu, %zu)", i0, i1,
		      i0_want, i1_want);
		CHECK_NEAR(periods, periods_want, 1e-9);
	}
}

static void test_window(void)
{
	const double w1 = TWO_PI; /* a period of 1 s */
	times_uniform(T, 1050, 0.0, 0.01);
	/* 1000 samples of 0.01 s are exactly ten periods. */
	check_window(T, 1000, w1, 0.0, 1, 3, PMM_OK, 0, 1000, 10.0);
	check_window(T, 1000, w1, 2.0, 1, 3, PMM_OK, 200, 1000, 8.0);
	check_window(T, 1050, w1, 0.0, 1, 3, PMM_OK, 0, 1000, 10.0);
	/* From 1.5 s to the end of the last sample's step, 10.50 s: 9 periods. */
	check_window(T, 1050, w1, 1.5, 1, 3, PMM_OK, 150, 1050, 9.0);
	/* Without whole periods: all from the skip on; 1000 steps of 0.01 s. */
	check_window(T, 1050, w1, 0.5, 0, 3, PMM_OK, 50, 1050, 10.0);
	/* A period of 0.987 s: [0, 9.87) holds samples 0..986. */
	check_window(T, 1000, TWO_PI / 0.987, 0.0, 1, 3, PMM_OK, 0, 987, 10.0);
	/* Too little left. */
	check_window(T, 1000, w1, 9.5, 1, 3, PMM_EDATA, 0, 0, 0.0);
	check_window(T, 1000, w1, 9.2, 0, 3, PMM_EDATA, 0, 0, 0.0);
	check_window(T, 1000, w1, 20.0, 1, 3, PMM_EDATA, 0, 0, 0.0);
	/* 12 samples over 3 periods: enough for K = 2 (6), not for K = 8 (18). */
	double ts[12];
	times_uniform(ts, 12, 0.0, 0.25);
	check_window(ts, 12, w1, 0.0, 1, 2, PMM_OK, 0, 12, 3.0);
	check_window(ts, 12, w1, 0.0, 1, 8, PMM_EDATA, 0, 0, 0.0);
	/* Bad arguments. */
	size_t i0, i1;
	double p;
	CHECK(pmm_harmonics_window(T, 1000, 0.0, 0.0, 1, 3, &i0, &i1, &p) == PMM_EINVAL, "omega 0");
	CHECK(pmm_harmonics_window(T, 1000, w1, -1.0, 1, 3, &i0, &i1, &p) == PMM_EINVAL, "skip < 0");
	CHECK(pmm_harmonics_window(T, 1000, w1, NAN, 1, 3, &i0, &i1, &p) == PMM_EINVAL, "skip NaN");
	CHECK(pmm_harmonics_window(T, 1000, w1, 0.0, 1, 0, &i0, &i1, &p) == PMM_EINVAL, "K 0");
	CHECK(pmm_harmonics_window(T, 1, w1, 0.0, 1, 1, &i0, &i1, &p) == PMM_EINVAL, "n 1");
	CHECK(pmm_harmonics_window(T, 1000, w1, 0.0, 1, 3, NULL, &i1, &p) == PMM_EINVAL, "NULL");
	double back[4] = {0.0, 1.0, 0.5, 2.0};
	CHECK(pmm_harmonics_window(back, 4, w1, 0.0, 1, 1, &i0, &i1, &p) == PMM_EINVAL, "unsorted");

	/* Jittered times: the rule as inequalities. t[i0] is the first sample
	 * at or after t[0] + skip P; the window holds exactly the samples in
	 * [t[i0], t[i0] + N P); N + 1 periods would run past the last sample's
	 * step. */
	rng r = {4242};
	const double P = 0.73;
	times_jittered(T, 2000, 0.0, 0.011, &r);
	for (double skip = 0.0; skip < 3.0; skip += 0.37) {
		size_t a, b;
		double N;
		if (pmm_harmonics_window(T, 2000, TWO_PI / P, skip, 1, 3, &a, &b, &N) != PMM_OK) {
			CHECK(0, "window with skip %g", skip);
			continue;
		}
		double end = T[1999] + (T[1999] - T[1998]);
		CHECK(N == floor(N) && N >= 1.0, "N %g", N);
		CHECK(T[a] >= T[0] + skip * P && (a == 0 || T[a - 1] < T[0] + skip * P), "i0 %zu", a);
		CHECK(T[b - 1] < T[a] + N * P && (b == 2000 || T[b] >= T[a] + N * P), "i1 %zu", b);
		CHECK(T[a] + N * P <= end && T[a] + (N + 1.0) * P > end, "N %g", N);
	}
}

/* ---- errors ---------------------------------------------------------------------- */

static void test_fit_errors(void)
{
	const double omega = 1.0;
	times_uniform(T, 100, 0.0, 0.1);
	signal s = signal_ref(omega, 0.0);
	sample(&s, T, 100, 0.0, NULL, X);
	pmm_fourier f[2];
	const double *xs[2] = {X, NULL};
	/* n must reach 2K + 2 (one degree of freedom for s^2). */
	CHECK(fit1(T, 7, X, omega, 0.0, 3, f) == PMM_EINVAL, "n 7, K 3");
	CHECK(fit1(T, 8, X, omega, 0.0, 3, f) != PMM_EINVAL, "n 8, K 3 is admissible");
	CHECK(fit1(T, 100, X, omega, 0.0, 0, f) == PMM_EINVAL, "K 0");
	CHECK(fit1(T, 100, X, omega, 0.0, PMM_HARMONICS_MAX + 1, f) == PMM_EINVAL, "K > max");
	CHECK(fit1(T, 100, X, 0.0, 0.0, 1, f) == PMM_EINVAL, "omega 0");
	CHECK(fit1(T, 100, X, -1.0, 0.0, 1, f) == PMM_EINVAL, "omega < 0");
	CHECK(fit1(T, 100, X, NAN, 0.0, 1, f) == PMM_EINVAL, "omega NaN");
	CHECK(fit1(T, 100, X, INFINITY, 0.0, 1, f) == PMM_EINVAL, "omega inf");
	CHECK(fit1(T, 100, X, omega, NAN, 1, f) == PMM_EINVAL, "t0 NaN");
	CHECK(fit1(NULL, 100, X, omega, 0.0, 1, f) == PMM_EINVAL, "t NULL");
	CHECK(fit1(T, 100, X, omega, 0.0, 1, NULL) == PMM_EINVAL, "out NULL");
	CHECK(pmm_harmonics_fit(T, 100, NULL, 1, omega, 0.0, 1, f) == PMM_EINVAL, "x NULL");
	CHECK(pmm_harmonics_fit(T, 100, xs, 0, omega, 0.0, 1, f) == PMM_EINVAL, "nch 0");
	CHECK(pmm_harmonics_fit(T, 100, xs, 2, omega, 0.0, 1, f) == PMM_EINVAL, "x[1] NULL");
	X[50] = NAN;
	CHECK(fit1(T, 100, X, omega, 0.0, 1, f) == PMM_EINVAL, "NaN in x");
	X[50] = INFINITY;
	CHECK(fit1(T, 100, X, omega, 0.0, 1, f) == PMM_EINVAL, "inf in x");
	X[50] = 0.0;
	T[30] = INFINITY;
	CHECK(fit1(T, 100, X, omega, 0.0, 1, f) == PMM_EINVAL, "inf in t");
	T[30] = NAN;
	CHECK(fit1(T, 100, X, omega, 0.0, 1, f) == PMM_EINVAL, "NaN in t");

	/* Windows far shorter than a period: K = 3 on a tenth or a twentieth
	 * of a period cannot separate the harmonics (PMM_ESINGULAR) ... */
	const double P = TWO_PI / omega;
	for (int q = 0; q < 2; q++) {
		double frac = q == 0 ? 0.1 : 0.05;
		times_uniform(T, 1000, 50.0, frac * P / 1000.0);
		sample(&s, T, 1000, 0.0, NULL, X);
		CHECK(fit1(T, 1000, X, omega, 0.0, 3, f) == PMM_ESINGULAR, "K 3 on %g period", frac);
	}
	/* ... whereas K = 1 on a twentieth of a period is a well-posed (if
	 * noise-sensitive) problem, accepted and exact on exact data; the
	 * documented limit is the condition number, not the window length. */
	signal s1 = {.c0 = 0.3, .omega = omega, .t0 = 0.0, .K = 1};
	s1.a[1] = 0.7; s1.b[1] = -0.2;
	sample(&s1, T, 1000, 0.0, NULL, X);
	CHECK(fit1(T, 1000, X, omega, 0.0, 1, f) == PMM_OK, "K 1 on 0.05 period");
	check_coefs(f, &s1, 1e-8);
	/* All samples at one instant. */
	for (size_t i = 0; i < 10; i++)
		T[i] = 4.0;
	CHECK(fit1(T, 10, X, omega, 0.0, 1, f) == PMM_ESINGULAR, "one instant");
}

/* ---- frequency ------------------------------------------------------------------------ */

static void test_omega_exact(void)
{
	const double omega = 0.8, P = TWO_PI / omega;
	const size_t n = 1000; /* 20 periods, 50 samples each */
	signal s = signal_ref(omega, 1.0);
	times_uniform(T, n, 0.0, P / 50.0);
	sample(&s, T, n, 0.0, NULL, X);
	double w = 0.0;
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.07 * omega, 0.15, 3, &w) == PMM_OK, "K 3");
	CHECK_REL(w, omega, 1e-9);
	/* A long record (200 periods) goes through the staged search. */
	const size_t nl = 8000;
	times_uniform(T, nl, 0.0, P / 40.0);
	sample(&s, T, nl, 0.0, NULL, X);
	CHECK(pmm_harmonics_estimate_omega(T, nl, X, 0.9 * omega, 0.2, 3, &w) == PMM_OK, "long");
	CHECK_REL(w, omega, 1e-9);
}

/* A noisy sine, A = 1, sigma = 0.05, 6000 samples over T = 300 s. The
 * Cramer-Rao bound of the frequency of a real sinusoid in white noise is
 * sd(w) = sqrt(24) sigma / (A sqrt(n) T) (rad/s), about 1.0e-5 here, and the
 * least-squares estimator attains it. One estimate must be within 5 bounds;
 * the RMS error of 40 estimates (which has a 11 % relative spread) within
 * [0.7, 1.4] bounds. */
static void test_omega_noisy(void)
{
	rng r = {8675309};
	const double omega = 0.5, sigma = 0.05, Tlen = 300.0;
	const size_t n = 6000;
	signal s = {.c0 = 0.2, .omega = omega, .t0 = 0.0, .K = 1};
	s.a[1] = 0.6; s.b[1] = 0.8; /* A = 1 */
	times_uniform(T, n, 0.0, Tlen / (double)n);
	const double crlb = sqrt(24.0) * sigma / (sqrt((double)n) * Tlen);
	double sum2 = 0.0;
	const int trials = 40;
	for (int it = 0; it < trials; it++) {
		sample(&s, T, n, sigma, &r, X);
		double w = 0.0;
		int rc = pmm_harmonics_estimate_omega(T, n, X, 1.05 * omega, 0.1, 1, &w);
		CHECK(rc == PMM_OK, "trial %d: %s", it, pmm_error_string(rc));
		if (it == 0)
			CHECK_NEAR(w, omega, 5.0 * crlb);
		sum2 += (w - omega) * (w - omega);
	}
	double rms = sqrt(sum2 / trials);
	CHECK(rms > 0.7 * crlb && rms < 1.4 * crlb, "rms error %g, bound %g", rms, crlb);
}

static void test_omega_errors(void)
{
	const double omega = 1.0;
	const size_t n = 800;
	signal s = signal_ref(omega, 0.0);
	times_uniform(T, n, 0.0, 0.1);
	sample(&s, T, n, 0.0, NULL, X);
	double w;
	/* The true frequency just outside the range, within the main lobe of
	 * the RSS (half-width 2 pi / 80 s = 0.079 rad/s): the RSS rises from the
	 * near end, so the minimum sits on the boundary. (Far outside, a side
	 * lobe may hold an interior minimum: see docs/harmonic-fit.md.) */
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.06, 0.04, 3, &w) == PMM_EFAILED, "above");
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 0.94, 0.04, 3, &w) == PMM_EFAILED, "below");
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.05, 0.1, 3, &w) == PMM_OK, "inside");
	CHECK_REL(w, omega, 1e-9);
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.0, 0.0, 3, &w) == PMM_EINVAL, "range 0");
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.0, 1.0, 3, &w) == PMM_EINVAL, "range 1");
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 0.0, 0.1, 3, &w) == PMM_EINVAL, "omega0 0");
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.0, 0.1, 0, &w) == PMM_EINVAL, "K 0");
	CHECK(pmm_harmonics_estimate_omega(T, 7, X, 1.0, 0.1, 3, &w) == PMM_EINVAL, "n 7");
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.0, 0.1, 3, NULL) == PMM_EINVAL, "NULL");
	X[3] = NAN;
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.0, 0.1, 3, &w) == PMM_EINVAL, "NaN x");
	T[5] = T[4];
	CHECK(pmm_harmonics_estimate_omega(T, n, X, 1.0, 0.1, 3, &w) == PMM_EINVAL, "t repeats");
}

int main(void)
{
	static check_step *const steps[] = {test_exact_whole_periods, test_exact_fractional_periods,
					    test_exact_jittered, test_multichannel, test_whole_window_dft,
					    test_noise_standard_errors, test_se_monte_carlo,
					    test_constant_channel, test_eval, test_shift, test_window,
					    test_fit_errors, test_omega_exact, test_omega_noisy,
					    test_omega_errors};
	return check_run(CHECK_STEPS(steps));
}
