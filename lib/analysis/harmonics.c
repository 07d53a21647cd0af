/* Least-squares harmonic analysis of PMM channels: the mean and harmonics
 * 1..K of several channels that share one time base, their standard errors
 * and fit quality; the fundamental frequency from a motion channel; and the
 * choice of the analysis window. The theory and every formula used here is in
 * docs/harmonic-fit.md.
 *
 * The fit makes two passes over the samples. Pass 1 accumulates the normal
 * equations: the normal matrix depends on the times only, so it is shared by
 * all channels and is built from the moments sum cos(m theta), sum sin(m theta)
 * (m = 0..2K) through the product-to-sum identities; each channel adds only its
 * right-hand side. Pass 2 recomputes the basis and sums the residuals exactly
 * (not as y'y - b'X'y, which cancels badly when the fit is good). The basis is
 * formed per block of samples, one cos and one sin of the fundamental per
 * sample and the higher harmonics by angle addition, and reused by every
 * channel. Phases are taken about the window's mid time (smaller arguments,
 * a better conditioned matrix) and the coefficients are rotated to the
 * caller's origin at the end. Memory is O(K^2) on the stack: the per-channel
 * accumulators live in the caller's out[c] until the results replace them. */
#include <pmm/error.h>
#include <pmm/harmonics.h>

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

/* Unknowns of a fit: the mean and a cos and a sin per harmonic. */
#define HARM_P_MAX (2 * PMM_HARMONICS_MAX + 1)
/* Row width of pass 1, which also needs harmonics K+1..2K for the moments. */
#define HARM_ROW_MAX (4 * PMM_HARMONICS_MAX + 1)
/* Samples per block: the basis of a block is formed once and used by every
 * channel; block partial sums also keep the rounding of long sums small. */
#define HARM_BLOCK 64
/* Reciprocal 1-norm condition number of the Jacobi-scaled normal matrix below
 * which the harmonics are declared inseparable (PMM_ESINGULAR). The normal
 * equations square the condition of the design matrix, so 1e-10 still leaves
 * about six correct digits in the worst accepted case. */
#define HARM_RCOND_MIN 1e-10
/* Relative accuracy of the frequency refinement, and the coarse scan step as
 * a fraction of the side-lobe width 2 pi / T of the RSS(omega) curve. */
#define HARM_OMEGA_RTOL 1e-10
#define HARM_SCAN_PER_LOBE 8
#define HARM_SCAN_MIN 9
#define HARM_BRENT_MAXIT 200
#define HARM_STAGE_PERIODS 16.0
#define HARM_STAGE_GROWTH 4.0
/* M_PI is not in strict C11 / POSIX. */
#define HARM_TWO_PI 6.283185307179586476925286766559

/* The normal matrix of one time base, its Jacobi scaling and inverse. */
typedef struct harm_normal {
	int p;                                   /* 2K + 1 */
	double scale[HARM_P_MAX];                /* 1 / sqrt(A_jj) */
	double chol[HARM_P_MAX][HARM_P_MAX];     /* lower Cholesky factor of the scaled A */
	double inv[HARM_P_MAX][HARM_P_MAX];      /* inverse of the scaled A */
} harm_normal;

/* ---- basis ---------------------------------------------------------------- */

/* Fills rows[j] = [1, cos th, sin th, cos 2th, sin 2th, ... up to kmax] with
 * th = omega (t[j] - tm). One cos and one sin per sample; the rest by angle
 * addition, whose error grows only linearly with k. */
/* Non-zero when the block's times are evenly spaced so closely that rotating
 * the first sample's phase by omega*h per step loses nothing (the phase error
 * of a time stamp off the grid stays below 1e-13 rad, or within the stamps'
 * own rounding): then one cos and sin
 * per block replace one per sample. Logs written by a clocked logger are like
 * that; jittered ones take the general path. */
static int harm_even_block(const double *t, size_t len, double omega, double *h)
{
	if (len < 4)
		return 0;
	*h = (t[len - 1] - t[0]) / (double)(len - 1);
	/* off the grid by less than 1e-13 rad of phase, or than the rounding of
	 * the time stamps themselves (a few ulp of t) */
	const double tol = fmax(1e-13 / omega, 8 * DBL_EPSILON * fmax(fabs(t[0]), fabs(t[len - 1])));
	for (size_t j = 1; j < len - 1; j++)
		if (!(fabs(t[j] - (t[0] + (double)j * *h)) <= tol))  /* NaN too */
			return 0;
	return 1;
}

static void harm_rows(const double *t, size_t len, double omega, double tm,
		      int kmax, double rows[][HARM_ROW_MAX])
{
	double h, cr = 0, sr = 0, cp = 0, sp = 0;
	const int even = harm_even_block(t, len, omega, &h);
	if (even) {
		cr = cos(omega * h);
		sr = sin(omega * h);
	}
	for (size_t j = 0; j < len; j++) {
		double c1, s1;
		if (!even || j == 0) {
			double th = omega * (t[j] - tm);
			c1 = cos(th);
			s1 = sin(th);
		} else {
			c1 = cp * cr - sp * sr;
			s1 = sp * cr + cp * sr;
		}
		cp = c1;
		sp = s1;
		double *r = rows[j];
		r[0] = 1.0;
		r[1] = c1;
		r[2] = s1;
		double c = c1, s = s1;
		for (int k = 2; k <= kmax; k++) {
			double cn = c * c1 - s * s1;
			double sn = s * c1 + c * s1;
			r[2 * k - 1] = cn;
			r[2 * k] = sn;
			c = cn;
			s = sn;
		}
	}
}

/* Adds sum_j rows[j][col] * (xc[j] - ref) to acc[col], col < P. P is a
 * compile-time constant at every call (see harm_accumulate) so the column loop
 * unrolls and the partial sums stay in registers. */
static inline void harm_rhs_block(int P, const double rows[][HARM_ROW_MAX],
				  const double *xc, size_t len, double ref,
				  double *acc)
{
	double s[HARM_P_MAX] = {0};
	for (size_t j = 0; j < len; j++) {
		double y = xc[j] - ref;
		for (int col = 0; col < P; col++)
			s[col] += rows[j][col] * y;
	}
	for (int col = 0; col < P; col++)
		acc[col] += s[col];
}

static void harm_accumulate(int p, const double rows[][HARM_ROW_MAX],
			    const double *xc, size_t len, double ref, double *acc)
{
	switch (p) {
	case 3: harm_rhs_block(3, rows, xc, len, ref, acc); break;
	case 5: harm_rhs_block(5, rows, xc, len, ref, acc); break;
	case 7: harm_rhs_block(7, rows, xc, len, ref, acc); break;
	case 9: harm_rhs_block(9, rows, xc, len, ref, acc); break;
	default: harm_rhs_block(p, rows, xc, len, ref, acc); break;
	}
}

/* Sum of squared residuals and of squared deviations from mean for one
 * channel over one block. coef is in the y = x - ref frame. */
static inline void harm_resid_block(int P, const double rows[][HARM_ROW_MAX],
				    const double *xc, size_t len, double ref,
				    const double *coef, double mean,
				    double *rss, double *ss)
{
	double r2 = 0.0, d2 = 0.0;
	for (size_t j = 0; j < len; j++) {
		double f = 0.0;
		for (int col = 0; col < P; col++)
			f += coef[col] * rows[j][col];
		double r = (xc[j] - ref) - f;
		double d = xc[j] - mean;
		r2 += r * r;
		d2 += d * d;
	}
	*rss += r2;
	*ss += d2;
}

static void harm_residuals(int p, const double rows[][HARM_ROW_MAX],
			   const double *xc, size_t len, double ref,
			   const double *coef, double mean, double *rss, double *ss)
{
	switch (p) {
	case 3: harm_resid_block(3, rows, xc, len, ref, coef, mean, rss, ss); break;
	case 5: harm_resid_block(5, rows, xc, len, ref, coef, mean, rss, ss); break;
	case 7: harm_resid_block(7, rows, xc, len, ref, coef, mean, rss, ss); break;
	case 9: harm_resid_block(9, rows, xc, len, ref, coef, mean, rss, ss); break;
	default: harm_resid_block(p, rows, xc, len, ref, coef, mean, rss, ss); break;
	}
}

/* ---- per-channel workspace in out[c] --------------------------------------
 * Between the passes out[c] holds, in the phase frame of tm and the value
 * frame y = x - x[c][0]: c0 and a[k], b[k] = first the right-hand side X'y,
 * then the solution; higher_share = the sample mean of x; rms_residual and
 * rms_signal = the running sums of squares. harm_coef_get/put pack these as
 * the vector [c0, a1, b1, a2, b2, ...]. */

static void harm_coef_get(const pmm_fourier *f, int K, double *v)
{
	v[0] = f->c0;
	for (int k = 1; k <= K; k++) {
		v[2 * k - 1] = f->a[k];
		v[2 * k] = f->b[k];
	}
}

static void harm_coef_put(pmm_fourier *f, int K, const double *v)
{
	f->c0 = v[0];
	for (int k = 1; k <= K; k++) {
		f->a[k] = v[2 * k - 1];
		f->b[k] = v[2 * k];
	}
}

static void harm_workspace_clear(pmm_fourier *out, size_t nch)
{
	for (size_t c = 0; c < nch; c++) {
		memset(&out[c], 0, sizeof out[c]);
	}
}

/* ---- pass 1: moments and right-hand sides --------------------------------- */

/* mom[m] = sum cos(m th) at 2m-1 and sum sin(m th) at 2m, m = 1..2K. */
static int harm_pass1(const double *t, size_t n, const double *const *x,
		      size_t nch, double omega, double tm, int K,
		      double mom[HARM_ROW_MAX], pmm_fourier *out)
{
	const int p = 2 * K + 1, w = 4 * K + 1;
	double rows[HARM_BLOCK][HARM_ROW_MAX];
	for (int col = 0; col < w; col++)
		mom[col] = 0.0;
	for (size_t i = 0; i < n; i += HARM_BLOCK) {
		size_t len = n - i < HARM_BLOCK ? n - i : HARM_BLOCK;
		harm_rows(t + i, len, omega, tm, 2 * K, rows);
		double m[HARM_ROW_MAX] = {0};
		for (size_t j = 0; j < len; j++)
			for (int col = 1; col < w; col++)
				m[col] += rows[j][col];
		for (int col = 1; col < w; col++)
			mom[col] += m[col];
		for (size_t c = 0; c < nch; c++) {
			double acc[HARM_P_MAX];
			harm_coef_get(&out[c], K, acc);
			harm_accumulate(p, rows, x[c] + i, len, x[c][0], acc);
			harm_coef_put(&out[c], K, acc);
		}
	}
	/* Any NaN or infinity in t or x reaches these sums (cos of a
	 * non-finite phase is NaN), so one check here replaces a scan. */
	for (int col = 1; col < w; col++)
		if (!isfinite(mom[col]))
			return PMM_EINVAL;
	for (size_t c = 0; c < nch; c++) {
		double acc[HARM_P_MAX];
		harm_coef_get(&out[c], K, acc);
		for (int col = 0; col < p; col++)
			if (!isfinite(acc[col]))
				return PMM_EINVAL;
	}
	return PMM_OK;
}

/* ---- the normal matrix ----------------------------------------------------- */

/* Sum over samples of cos(m th) (sine = 0) or sin(m th) (sine = 1) for any
 * integer m, from the moments; m = 0 gives n and 0. */
static double harm_moment(const double *mom, size_t n, int m, int sine)
{
	if (m == 0)
		return sine ? 0.0 : (double)n;
	if (m < 0)
		return sine ? -harm_moment(mom, n, -m, 1) : harm_moment(mom, n, -m, 0);
	return mom[2 * m - 1 + sine];
}

/* The entry of X'X for basis functions u and v (0 = 1, 2k-1 = cos k th,
 * 2k = sin k th) by the product-to-sum identities. */
static double harm_gram(const double *mom, size_t n, int u, int v)
{
	if (u == 0 && v == 0)
		return (double)n;
	if (u == 0 || v == 0) {
		int q = u == 0 ? v : u;
		return harm_moment(mom, n, (q + 1) / 2, q % 2 == 0);
	}
	int j = (u + 1) / 2, k = (v + 1) / 2;
	int su = u % 2 == 0, sv = v % 2 == 0;
	if (!su && !sv) /* cos j cos k */
		return 0.5 * (harm_moment(mom, n, j - k, 0) + harm_moment(mom, n, j + k, 0));
	if (su && sv)   /* sin j sin k */
		return 0.5 * (harm_moment(mom, n, j - k, 0) - harm_moment(mom, n, j + k, 0));
	if (su)         /* sin j cos k */
		return 0.5 * (harm_moment(mom, n, j + k, 1) + harm_moment(mom, n, j - k, 1));
	return 0.5 * (harm_moment(mom, n, k + j, 1) + harm_moment(mom, n, k - j, 1));
}

/* In-place Cholesky A = L L' of the lower triangle of a (p x p). Returns
 * PMM_ESINGULAR unless every pivot is positive. */
static int harm_cholesky(int p, double a[][HARM_P_MAX])
{
	for (int j = 0; j < p; j++) {
		double d = a[j][j];
		for (int k = 0; k < j; k++)
			d -= a[j][k] * a[j][k];
		if (!(d > 0.0))
			return PMM_ESINGULAR;
		d = sqrt(d);
		a[j][j] = d;
		for (int i = j + 1; i < p; i++) {
			double s = a[i][j];
			for (int k = 0; k < j; k++)
				s -= a[i][k] * a[j][k];
			a[i][j] = s / d;
		}
	}
	return PMM_OK;
}

/* Solves L L' z = b in place. */
static void harm_chol_solve(int p, const double l[][HARM_P_MAX], double *b)
{
	for (int i = 0; i < p; i++) {
		double s = b[i];
		for (int k = 0; k < i; k++)
			s -= l[i][k] * b[k];
		b[i] = s / l[i][i];
	}
	for (int i = p - 1; i >= 0; i--) {
		double s = b[i];
		for (int k = i + 1; k < p; k++)
			s -= l[k][i] * b[k];
		b[i] = s / l[i][i];
	}
}

static double harm_norm1(int p, const double a[][HARM_P_MAX])
{
	double best = 0.0;
	for (int j = 0; j < p; j++) {
		double s = 0.0;
		for (int i = 0; i < p; i++)
			s += fabs(a[i][j]);
		if (s > best)
			best = s;
	}
	return best;
}

/* Builds, scales, factors and inverts the normal matrix. The Jacobi scaling
 * makes the condition test independent of n and of the basis' magnitudes;
 * the inverse is needed anyway for the standard errors, so the condition
 * number is computed exactly rather than estimated. */
static int harm_normal_setup(const double *mom, size_t n, int K, harm_normal *nm)
{
	const int p = 2 * K + 1;
	double a[HARM_P_MAX][HARM_P_MAX] = {{0}};
	nm->p = p;
	for (int u = 0; u < p; u++) {
		double d = harm_gram(mom, n, u, u);
		if (!(d > 0.0))
			return PMM_ESINGULAR;
		nm->scale[u] = 1.0 / sqrt(d);
	}
	for (int u = 0; u < p; u++)
		for (int v = 0; v < p; v++)
			a[u][v] = harm_gram(mom, n, u, v) * nm->scale[u] * nm->scale[v];
	memcpy(nm->chol, a, sizeof a);
	if (harm_cholesky(p, nm->chol) != PMM_OK)
		return PMM_ESINGULAR;
	for (int j = 0; j < p; j++) {
		double e[HARM_P_MAX] = {0};
		e[j] = 1.0;
		harm_chol_solve(p, (const double(*)[HARM_P_MAX])nm->chol, e);
		for (int i = 0; i < p; i++)
			nm->inv[i][j] = e[i];
	}
	double rcond = 1.0 / (harm_norm1(p, (const double(*)[HARM_P_MAX])a) *
			      harm_norm1(p, (const double(*)[HARM_P_MAX])nm->inv));
	if (!(rcond >= HARM_RCOND_MIN))
		return PMM_ESINGULAR;
	return PMM_OK;
}

/* Replaces the right-hand side in out[c] by the solution (same frames), and
 * stores the sample mean for pass 2. */
static void harm_solve_channel(const harm_normal *nm, int K, size_t n,
			       double ref, pmm_fourier *f)
{
	double v[HARM_P_MAX];
	harm_coef_get(f, K, v);
	double mean = ref + v[0] / (double)n;
	for (int i = 0; i < nm->p; i++)
		v[i] *= nm->scale[i];
	harm_chol_solve(nm->p, (const double(*)[HARM_P_MAX])nm->chol, v);
	for (int i = 0; i < nm->p; i++)
		v[i] *= nm->scale[i];
	harm_coef_put(f, K, v);
	f->higher_share = mean;
	f->rms_residual = 0.0;
	f->rms_signal = 0.0;
}

/* ---- pass 2: residuals ----------------------------------------------------- */

static int harm_pass2(const double *t, size_t n, const double *const *x,
		      size_t nch, double omega, double tm, int K, pmm_fourier *out)
{
	const int p = 2 * K + 1;
	double rows[HARM_BLOCK][HARM_ROW_MAX];
	for (size_t i = 0; i < n; i += HARM_BLOCK) {
		size_t len = n - i < HARM_BLOCK ? n - i : HARM_BLOCK;
		harm_rows(t + i, len, omega, tm, K, rows);
		for (size_t c = 0; c < nch; c++) {
			double coef[HARM_P_MAX];
			harm_coef_get(&out[c], K, coef);
			harm_residuals(p, rows, x[c] + i, len, x[c][0], coef,
				       out[c].higher_share, &out[c].rms_residual,
				       &out[c].rms_signal);
		}
	}
	for (size_t c = 0; c < nch; c++)
		if (!isfinite(out[c].rms_residual) || !isfinite(out[c].rms_signal))
			return PMM_EINVAL; /* finite values whose squares overflow */
	return PMM_OK;
}

/* ---- results ---------------------------------------------------------------- */

/* Turns the workspace of one channel into its result: rotates the harmonics
 * from the phase origin tm to t0 (exactly, with their covariance), and fills
 * the standard errors and quality measures. */
static void harm_finish_channel(const harm_normal *nm, int K, size_t n,
				double omega, double tm, double t0, double ref,
				pmm_fourier *f)
{
	const int p = nm->p;
	double rss = f->rms_residual, ss = f->rms_signal;
	double s2 = rss / (double)(n - (size_t)p);
	double v[HARM_P_MAX];
	harm_coef_get(f, K, v);
	f->K = K;
	f->omega = omega;
	f->t0 = t0;
	f->n = n;
	f->c0 = ref + v[0];
	f->se_c0 = sqrt(s2 * nm->inv[0][0]) * nm->scale[0];
	f->a[0] = f->b[0] = f->se_a[0] = f->se_b[0] = 0.0;
	double amp2_1 = 0.0, amp2_all = 0.0, var_amp1 = 0.0;
	for (int k = 1; k <= K; k++) {
		int ia = 2 * k - 1, ib = 2 * k;
		double phi = k * omega * (t0 - tm);
		double cph = cos(phi), sph = sin(phi);
		double a = v[ia], b = v[ib];
		double vaa = s2 * nm->inv[ia][ia] * nm->scale[ia] * nm->scale[ia];
		double vbb = s2 * nm->inv[ib][ib] * nm->scale[ib] * nm->scale[ib];
		double vab = s2 * nm->inv[ia][ib] * nm->scale[ia] * nm->scale[ib];
		f->a[k] = a * cph + b * sph;
		f->b[k] = -a * sph + b * cph;
		f->se_a[k] = sqrt(fmax(0.0, cph * cph * vaa + sph * sph * vbb + 2.0 * cph * sph * vab));
		f->se_b[k] = sqrt(fmax(0.0, sph * sph * vaa + cph * cph * vbb - 2.0 * cph * sph * vab));
		double amp2 = a * a + b * b;
		if (k == 1) {
			amp2_1 = amp2;
			/* the amplitude's variance to first order (delta method):
			 * grad = (a, b) / A, invariant under the rotation to t0 */
			if (amp2 > 0.0)
				var_amp1 = (a * a * vaa + b * b * vbb + 2.0 * a * b * vab) / amp2;
		}
		amp2_all += amp2;
	}
	for (int k = K + 1; k <= PMM_HARMONICS_MAX; k++)
		f->a[k] = f->b[k] = f->se_a[k] = f->se_b[k] = 0.0;
	f->rms_residual = sqrt(rss / (double)n);
	f->rms_signal = sqrt(ss / (double)n);
	f->higher_share = (K > 1 && amp2_all > 0.0) ? (amp2_all - amp2_1) / amp2_all : 0.0;
	double amp1 = sqrt(amp2_1);
	if (f->rms_residual > 0.0)
		f->snr = amp1 / (sqrt(2.0) * f->rms_residual);
	else
		f->snr = amp1 > 0.0 ? INFINITY : 0.0;
	double se_amp1 = sqrt(fmax(0.0, var_amp1));
	if (se_amp1 > 0.0)
		f->snr_estimate = amp1 / se_amp1;
	else
		f->snr_estimate = amp1 > 0.0 ? INFINITY : 0.0;
}

/* ---- public: the fit -------------------------------------------------------- */

static int harm_fit_args(const double *t, size_t n, const double *const *x,
			 size_t nch, double omega, double t0, int K,
			 const pmm_fourier *out)
{
	if (!t || !x || !out || nch == 0)
		return PMM_EINVAL;
	if (K < 1 || K > PMM_HARMONICS_MAX)
		return PMM_EINVAL;
	if (n < (size_t)(2 * K + 2))
		return PMM_EINVAL;
	if (!(omega > 0.0) || !isfinite(omega) || !isfinite(t0))
		return PMM_EINVAL;
	for (size_t c = 0; c < nch; c++)
		if (!x[c])
			return PMM_EINVAL;
	return PMM_OK;
}

int pmm_harmonics_fit(const double *t, size_t n, const double *const *x,
		     size_t nch, double omega, double t0, int K,
		     pmm_fourier *out)
{
	int rc = harm_fit_args(t, n, x, nch, omega, t0, K, out);
	if (rc != PMM_OK)
		return rc;
	const double tm = 0.5 * (t[0] + t[n - 1]);
	if (!isfinite(tm))
		return PMM_EINVAL;
	double mom[HARM_ROW_MAX];
	harm_normal nm;
	harm_workspace_clear(out, nch);
	rc = harm_pass1(t, n, x, nch, omega, tm, K, mom, out);
	if (rc != PMM_OK)
		return rc;
	rc = harm_normal_setup(mom, n, K, &nm);
	if (rc != PMM_OK)
		return rc;
	for (size_t c = 0; c < nch; c++)
		harm_solve_channel(&nm, K, n, x[c][0], &out[c]);
	rc = harm_pass2(t, n, x, nch, omega, tm, K, out);
	if (rc != PMM_OK)
		return rc;
	for (size_t c = 0; c < nch; c++)
		harm_finish_channel(&nm, K, n, omega, tm, t0, x[c][0], &out[c]);
	return PMM_OK;
}

/* ---- public: using a fit ---------------------------------------------------- */

double pmm_harmonics_amplitude(const pmm_fourier *f, int k)
{
	if (!f || k < 1 || k > f->K || k > PMM_HARMONICS_MAX)
		return NAN;
	return hypot(f->a[k], f->b[k]);
}

void pmm_harmonics_eval(const pmm_fourier *f, double t, double *x, double *dxdt,
		      double *d2xdt2)
{
	double th = f ? f->omega * (t - f->t0) : NAN;
	pmm_harmonics_eval_phase(f, cos(th), sin(th), x, dxdt, d2xdt2);
}

void pmm_harmonics_eval_phase(const pmm_fourier *f, double c1, double s1, double *x, double *dxdt,
			    double *d2xdt2)
{
	double v = NAN, d1 = NAN, d2 = NAN;
	if (f && f->K >= 1 && f->K <= PMM_HARMONICS_MAX) {
		double c = c1, s = s1;
		v = f->c0;
		d1 = d2 = 0.0;
		for (int k = 1; k <= f->K; k++) {
			double wk = k * f->omega;
			double in = f->a[k] * c + f->b[k] * s;   /* harmonic k */
			double qu = -f->a[k] * s + f->b[k] * c;  /* its quadrature */
			v += in;
			d1 += wk * qu;
			d2 -= wk * wk * in;
			double cn = c * c1 - s * s1;
			s = s * c1 + c * s1;
			c = cn;
		}
	}
	if (x)
		*x = v;
	if (dxdt)
		*dxdt = d1;
	if (d2xdt2)
		*d2xdt2 = d2;
}

void pmm_harmonics_shift(pmm_fourier *f, double t0_new)
{
	if (!f || f->K < 1 || f->K > PMM_HARMONICS_MAX)
		return;
	for (int k = 1; k <= f->K; k++) {
		double phi = k * f->omega * (t0_new - f->t0);
		double c = cos(phi), s = sin(phi);
		double a = f->a[k], b = f->b[k];
		f->a[k] = a * c + b * s;
		f->b[k] = -a * s + b * c;
		/* The a-b covariance is not kept in pmm_fourier; rotating the
		 * variances as if uncorrelated is exact when var a = var b and
		 * cov = 0 (whole periods, uniform samples). */
		double va = f->se_a[k] * f->se_a[k], vb = f->se_b[k] * f->se_b[k];
		f->se_a[k] = sqrt(c * c * va + s * s * vb);
		f->se_b[k] = sqrt(s * s * va + c * c * vb);
	}
	f->t0 = t0_new;
}

/* ---- public: the frequency ---------------------------------------------------- */

typedef struct harm_rss_ctx {
	const double *t;
	size_t n;
	const double *x;
	int K;
	int status;   /* first failure of a fit, PMM_OK while all succeed */
} harm_rss_ctx;

/* RSS of the K-harmonic fit at omega; +inf (and the status recorded) when
 * the fit fails. */
static double harm_rss(harm_rss_ctx *ctx, double omega)
{
	pmm_fourier f;
	const double *xs[1] = {ctx->x};
	int rc = pmm_harmonics_fit(ctx->t, ctx->n, xs, 1, omega, ctx->t[0], ctx->K, &f);
	if (rc != PMM_OK) {
		if (ctx->status == PMM_OK)
			ctx->status = rc;
		return INFINITY;
	}
	return f.rms_residual * f.rms_residual * (double)f.n;
}

/* Brent's minimisation (golden section with parabolic steps) of harm_rss on
 * the bracket [a, b] holding x with f(x) below f(a), f(b). */
static int harm_brent(harm_rss_ctx *ctx, double a, double b, double x, double fx,
		      double *xmin)
{
	const double cgold = 0.38196601125010515; /* (3 - sqrt 5) / 2 */
	double w = x, v = x, fw = fx, fv = fx, d = 0.0, e = 0.0;
	for (int it = 0; it < HARM_BRENT_MAXIT; it++) {
		double m = 0.5 * (a + b);
		double tol = HARM_OMEGA_RTOL * fabs(x) + DBL_MIN;
		double tol2 = 2.0 * tol;
		if (fabs(x - m) <= tol2 - 0.5 * (b - a)) {
			*xmin = x;
			return PMM_OK;
		}
		int golden = 1;
		if (fabs(e) > tol) {
			double r = (x - w) * (fx - fv);
			double q = (x - v) * (fx - fw);
			double pp = (x - v) * q - (x - w) * r;
			q = 2.0 * (q - r);
			if (q > 0.0)
				pp = -pp;
			else
				q = -q;
			double eold = e;
			e = d;
			if (fabs(pp) < fabs(0.5 * q * eold) && pp > q * (a - x) && pp < q * (b - x)) {
				d = pp / q;
				double u = x + d;
				if (u - a < tol2 || b - u < tol2)
					d = x < m ? tol : -tol;
				golden = 0;
			}
		}
		if (golden) {
			e = x < m ? b - x : a - x;
			d = cgold * e;
		}
		double u = fabs(d) >= tol ? x + d : x + (d > 0.0 ? tol : -tol);
		double fu = harm_rss(ctx, u);
		if (ctx->status != PMM_OK)
			return ctx->status;
		if (fu <= fx) {
			if (u < x)
				b = x;
			else
				a = x;
			v = w; fv = fw;
			w = x; fw = fx;
			x = u; fx = fu;
		} else {
			if (u < x)
				a = u;
			else
				b = u;
			if (fu <= fw || w == x) {
				v = w; fv = fw;
				w = u; fw = fu;
			} else if (fu <= fv || v == x || v == w) {
				v = u; fv = fu;
			}
		}
	}
	return PMM_EFAILED;
}

/* First index i >= from with t[i] >= when, or n. t is increasing. */
static size_t harm_first_at(const double *t, size_t n, size_t from, double when)
{
	size_t lo = from, hi = n;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (t[mid] < when)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

/* Points samples [i0, i1) of the record at the centred span of length len
 * (the whole record when len covers it or too few samples would remain), and
 * returns the span actually covered. */
static double harm_subwindow(harm_rss_ctx *ctx, const double *t, size_t n,
			     const double *x, double len)
{
	double mid = 0.5 * (t[0] + t[n - 1]);
	size_t i0 = harm_first_at(t, n, 0, mid - 0.5 * len);
	size_t i1 = harm_first_at(t, n, i0, mid + 0.5 * len);
	if (len >= t[n - 1] - t[0] || i1 - i0 < (size_t)(4 * ctx->K + 4)) {
		i0 = 0;
		i1 = n;
	}
	ctx->t = t + i0;
	ctx->x = x + i0;
	ctx->n = i1 - i0;
	return ctx->t[ctx->n - 1] - ctx->t[0];
}

/* Evaluates the RSS on a grid over [lo, hi] of spacing at most step and
 * returns the bracket around the lowest point; *edge tells whether that
 * point is an end of the grid (then the bracket is not one). */
static int harm_scan(harm_rss_ctx *ctx, double lo, double hi, double step,
		     double br[3], double *fbest, int *edge)
{
	double want = ceil((hi - lo) / step) + 1.0;
	size_t npt = want < HARM_SCAN_MIN ? HARM_SCAN_MIN : (size_t)want;
	size_t best = 0;
	*fbest = INFINITY;
	for (size_t i = 0; i < npt; i++) {
		double w = lo + (hi - lo) * (double)i / (double)(npt - 1);
		double fw = harm_rss(ctx, w);
		if (ctx->status != PMM_OK)
			return ctx->status;
		if (fw < *fbest) {
			*fbest = fw;
			best = i;
		}
	}
	*edge = best == 0 || best == npt - 1;
	size_t ia = best > 0 ? best - 1 : 0, ib = best + 1 < npt ? best + 1 : best;
	br[0] = lo + (hi - lo) * (double)ia / (double)(npt - 1);
	br[1] = lo + (hi - lo) * (double)best / (double)(npt - 1);
	br[2] = lo + (hi - lo) * (double)ib / (double)(npt - 1);
	return PMM_OK;
}

/* Finds the minimum over [lo, hi] by a full scan then Brent. */
static int harm_scan_refine(harm_rss_ctx *ctx, double lo, double hi,
			    double step, double *w)
{
	double br[3], fb;
	int edge;
	int rc = harm_scan(ctx, lo, hi, step, br, &fb, &edge);
	if (rc != PMM_OK)
		return rc;
	if (edge)
		return PMM_EFAILED;
	return harm_brent(ctx, br[0], br[2], br[1], fb, w);
}

/* Refines the estimate w of a shorter window on a longer one. The longer
 * window's main lobe is narrower but w is normally well inside it, so three
 * points a quarter lobe apart usually bracket the minimum already; if not, a
 * scan over the shorter window's lobe (then over the whole range) decides. */
static int harm_restage(harm_rss_ctx *ctx, double lo, double hi,
			double lobe_prev, double lobe, double *w)
{
	double a = fmax(lo, *w - 0.25 * lobe), b = fmin(hi, *w + 0.25 * lobe);
	double fa = harm_rss(ctx, a), fw = harm_rss(ctx, *w), fb = harm_rss(ctx, b);
	if (ctx->status != PMM_OK)
		return ctx->status;
	if (a < *w && *w < b && fw < fa && fw < fb)
		return harm_brent(ctx, a, b, *w, fw, w);
	double sl = fmax(lo, *w - lobe_prev), sh = fmin(hi, *w + lobe_prev);
	int rc = harm_scan_refine(ctx, sl, sh, lobe / HARM_SCAN_PER_LOBE, w);
	if (rc == PMM_EFAILED && (sl > lo || sh < hi))
		rc = harm_scan_refine(ctx, lo, hi, lobe / HARM_SCAN_PER_LOBE, w);
	return rc;
}

static int harm_omega_args(const double *t, size_t n, const double *x,
			   double omega0, double rel_range, int K,
			   const double *omega)
{
	if (!t || !x || !omega)
		return PMM_EINVAL;
	if (K < 1 || K > PMM_HARMONICS_MAX || n < (size_t)(2 * K + 2))
		return PMM_EINVAL;
	if (!(omega0 > 0.0) || !isfinite(omega0))
		return PMM_EINVAL;
	if (!(rel_range > 0.0 && rel_range < 1.0))
		return PMM_EINVAL;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
			return PMM_EINVAL;
	return PMM_OK;
}

/* The scan on the whole record would cost O(n^2) (its points grow with the
 * record's length as the lobes narrow), so long records are searched in
 * stages: a centred window of HARM_STAGE_PERIODS periods is scanned over the
 * whole range, and each following window, HARM_STAGE_GROWTH times longer,
 * only refines the previous estimate. The last stage is the whole record. */
int pmm_harmonics_estimate_omega(const double *t, size_t n, const double *x,
				double omega0, double rel_range, int K,
				double *omega)
{
	int rc = harm_omega_args(t, n, x, omega0, rel_range, K, omega);
	if (rc != PMM_OK)
		return rc;
	const double lo = omega0 * (1.0 - rel_range), hi = omega0 * (1.0 + rel_range);
	const double full = t[n - 1] - t[0];
	harm_rss_ctx ctx = {t, n, x, K, PMM_OK};
	double len = HARM_STAGE_PERIODS * HARM_TWO_PI / omega0;
	if (HARM_STAGE_GROWTH * len >= full)
		len = full;
	double span = harm_subwindow(&ctx, t, n, x, len);
	double lobe = HARM_TWO_PI / span, w;
	rc = harm_scan_refine(&ctx, lo, hi, lobe / HARM_SCAN_PER_LOBE, &w);
	while (rc == PMM_OK && ctx.n < n) {
		len *= HARM_STAGE_GROWTH;
		if (HARM_STAGE_GROWTH * len >= full)
			len = full;
		double lobe_prev = lobe;
		span = harm_subwindow(&ctx, t, n, x, len);
		lobe = HARM_TWO_PI / span;
		rc = harm_restage(&ctx, lo, hi, lobe_prev, lobe, &w);
	}
	if (rc != PMM_OK)
		return rc;
	/* A minimum pressed against an end of the range is not a minimum. */
	double tol = 4.0 * HARM_OMEGA_RTOL * w;
	if (w - lo <= tol || hi - w <= tol)
		return PMM_EFAILED;
	*omega = w;
	return PMM_OK;
}

/* ---- public: the window ----------------------------------------------------------- */

int pmm_harmonics_window(const double *t, size_t n, double omega,
			double skip_periods, int whole_periods, int K,
			size_t *i0, size_t *i1, double *periods)
{
	if (!t || !i0 || !i1 || !periods || n < 2)
		return PMM_EINVAL;
	if (K < 1 || K > PMM_HARMONICS_MAX)
		return PMM_EINVAL;
	if (!(omega > 0.0) || !isfinite(omega))
		return PMM_EINVAL;
	if (!(skip_periods >= 0.0) || !isfinite(skip_periods))
		return PMM_EINVAL;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
			return PMM_EINVAL;
	const double period = HARM_TWO_PI / omega;
	/* Times are compared with a slack far below one sample step and far
	 * above the rounding of t = i * dt, so that a boundary meant to fall on
	 * a sample does. */
	const double slack = 1e-6 * (t[n - 1] - t[0]) / (double)(n - 1);
	size_t a = harm_first_at(t, n, 0, t[0] + skip_periods * period - slack);
	if (a + 1 >= n)
		return PMM_EDATA;
	/* Each sample stands for the interval up to the next one; the last
	 * sample's interval is taken as long as the step before it. */
	double end = t[n - 1] + (t[n - 1] - t[n - 2]);
	size_t b = n;
	double np;
	if (whole_periods) {
		np = floor((end - t[a] + slack) / period);
		if (np >= 1.0)
			b = harm_first_at(t, n, a, t[a] + np * period - slack);
	} else {
		size_t m = n - a;
		np = (double)m * ((t[n - 1] - t[a]) / (double)(m - 1)) / period;
	}
	if (np * period < period - slack || b - a < (size_t)(2 * K + 2))
		return PMM_EDATA;
	*i0 = a;
	*i1 = b;
	*periods = np;
	return PMM_OK;
}
