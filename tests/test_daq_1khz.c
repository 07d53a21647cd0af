/* Fixture (c) of issue 13: a long, fast, unfiltered laboratory log, 1 kHz for
 * 600 s with 40 columns (7 that the analysis uses, 33 extra channels of the
 * logger: heave, pitch, gauges, spare inputs), holding the motion and forces
 * of the clean reference log of testdata/daq (testdata/daq/generate.py: pure
 * sway of the Esso Osaka model at 1:40, V = 0.5848 m/s, omega = 0.3768
 * rad/s, y0a = 0.2 m, linear deep-water derivatives, forces including the
 * model's inertia) with white Gaussian noise of fixed seed, large per sample
 * (sd 50 N on Y, 20 Lpp N m on N, 5 N on X: the per-sample signal-to-noise
 * ratio of Y' is about 2, of N' about 0.5).
 *
 * At about 175 MB the log is written at test time into the test's scratch
 * folder, not committed. Checked:
 *  - the channels resolve as `pmm check` resolves them (pmm_check_campaign):
 *    each mapped column found at its field among the 40, with the header's
 *    unit, no problem; rate 1000 Hz, 600 000 samples;
 *  - the harmonics agree with the closed form of the reference motion and
 *    forces within 5 standard errors stated here from the noise level and
 *    the number of samples alone (white noise, least squares on a whole
 *    number of periods: se(mean) = sd / sqrt(n), se(a1) = se(b1) =
 *    sd sqrt(2 / n)), and with the reference log's own harmonics within 5 of
 *    the two logs' standard errors combined (the reference's noise is
 *    uniform, amplitude 0.5 N, 0.5 N, 2 N m: sd = amplitude / sqrt(12));
 *  - the standard errors pmm reports are those of the theory (10 %);
 *  - the run is ok: not flagged 'snr' by the estimate-based verdict, though
 *    its per-sample ratio is below 5. */
#include "analysed.h"
#include "check.h"
#include "noise.h"
#include "tmpdir.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/check.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* generate.py's run */
static const double W = 0.3768, U = 0.5848, L = 8.125, RHO = 1000.0, M = 4875.7;
static const double YV = -2090e-5, YVD = -1694e-5, NV = -910e-5, NVD = -28.2e-5;
static const double RATE = 1000, DURATION = 600;
static const double SD_X = 5, SD_Y = 50, SD_N = 20 * 8.125, SD_U = 0.0005, SD_Y0 = 0.0002;
enum { NCOL = 40 };

static char dir[256];

/* a uniform deviate in [0, 1) on test_gauss's generator: the extra channels */
static double uniform(unsigned long *s)
{
	*s = *s * 6364136223846793005UL + 1442695040888963407UL;
	return (double)(*s >> 11) / 9007199254740992.0;
}

/* x with d decimals (d <= 9), as a logger writes fixed-point values; returns
 * the end. Faster than printf for 24 million numbers. */
static char *fixed(char *p, double x, int d)
{
	static const double pow10[] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
	long long v = llround(x * pow10[d]);
	if (v < 0) {
		*p++ = '-';
		v = -v;
	}
	char tmp[32];
	int n = 0;
	for (int k = 0; v > 0 || k <= d; k++) {
		if (k == d && d > 0)
			tmp[n++] = '.';
		tmp[n++] = (char)('0' + v % 10);
		v /= 10;
	}
	while (n > 0)
		*p++ = tmp[--n];
	return p;
}

/* where the used channels sit among the 40 fields (1-based), as a logger
 * configured by someone else puts them */
static const int F_TIME = 1, F_U = 4, F_Y0 = 11, F_PSI = 12, F_X = 25, F_Y = 26, F_N = 31;

static void header(FILE *f)
{
	static const char *const named[] = {"heave_fwd [mm]", "heave_aft [mm]", "pitch [deg]", "roll [deg]",
					    "Fz_fwd [N]", "Fz_aft [N]", "acc_x [m/s2]", "acc_y [m/s2]",
					    "T_water [degC]", "wave_probe [mm]"};
	fputs("Model 1:40 tanker, PMM pure sway, logger export\nfs = 1000 Hz, unfiltered\n", f);
	/* the used channels' names by field; the others named in turn */
	const char *used[NCOL + 1] = {NULL};
	used[F_TIME] = "Time [s]", used[F_U] = "V_carriage [m/s]", used[F_Y0] = "y_PMM [m]";
	used[F_PSI] = "psi_PMM [rad]", used[F_X] = "Fx_total [N]", used[F_Y] = "Fy_total [N]";
	used[F_N] = "Mz_total [N*m]";
	int extra = 0;
	for (int k = 1; k <= NCOL; k++) {
		if (k > 1)
			fputc(',', f);
		if (used[k])
			fputs(used[k], f);
		else if (extra < 10)
			fputs(named[extra++], f);
		else
			fprintf(f, "AI%02d [V]", extra++);
	}
	fputc('\n', f);
}

static int write_log(const char *path)
{
	FILE *f = fopen(path, "w");
	CHECK(f != NULL, "cannot write %s", path);
	if (!f)
		return -1;
	header(f);
	const double q = 0.5 * RHO * U * U;
	unsigned long s = 20261221UL;
	const size_t n = (size_t)(DURATION * RATE);
	char *line = malloc(2048);
	for (size_t i = 0; i < n && line; i++) {
		const double t = (double)i / RATE;
		const double v = 0.2 * W * cos(W * t), vd = -0.2 * W * W * sin(W * t);
		double val[NCOL + 1] = {0};
		int dec[NCOL + 1];
		for (int k = 1; k <= NCOL; k++) {
			/* extra channels: an offset, a slow drift and uniform noise */
			val[k] = 0.01 * k + 1e-5 * k * t + 0.05 * (uniform(&s) - 0.5);
			dec[k] = 4;
		}
		val[F_TIME] = t, dec[F_TIME] = 3;
		val[F_U] = U + SD_U * test_gauss(&s), dec[F_U] = 6;
		val[F_Y0] = 0.2 * sin(W * t) + SD_Y0 * test_gauss(&s), dec[F_Y0] = 7;
		val[F_PSI] = 0, dec[F_PSI] = 0;
		val[F_X] = -0.01 * q * L * L + SD_X * test_gauss(&s), dec[F_X] = 5;
		val[F_Y] = q * L * L * (YV * v / U + YVD * vd * L / (U * U)) - M * vd + SD_Y * test_gauss(&s), dec[F_Y] = 5;
		val[F_N] = q * L * L * L * (NV * v / U + NVD * vd * L / (U * U)) + SD_N * test_gauss(&s), dec[F_N] = 4;
		char *p = line;
		for (int k = 1; k <= NCOL; k++) {
			if (k > 1)
				*p++ = ',';
			p = fixed(p, val[k], dec[k]);
		}
		*p++ = '\n';
		fwrite(line, 1, (size_t)(p - line), f);
	}
	free(line);
	int bad = ferror(f) | fclose(f);
	CHECK(!bad && line, "writing %s", path);
	return bad ? -1 : 0;
}

/* |a - b| within k standard errors */
static void within(const char *what, double a, double b, double se, double k)
{
	CHECK(fabs(a - b) <= k * se, "%s: %.9g vs %.9g, %.2f se (se %.3g)", what, a, b, fabs(a - b) / se, se);
}

static void resolution(const pmm_campaign *c)
{
	pmm_check_report *rep = NULL;
	pmm_error e = {0};
	CHECK(pmm_check_campaign(c, &rep, &e) == PMM_OK, "check: %s", e.text);
	if (!rep)
		return;
	CHECK(rep->nrun == 1 && rep->nproblem == 0 && rep->nunresolved == 0, "%zu runs, %zu problems",
	      rep->nrun, rep->nproblem);
	const pmm_check_run *cr = &rep->run[0];
	for (size_t k = 0; k < cr->nproblem; k++)
		printf("problem: %s\n", cr->problem[k]);
	struct {
		int ch, field;
		const char *column, *unit;
	} want[] = {{PMM_CH_TIME, F_TIME, "Time [s]", "s"},     {PMM_CH_SPEED, F_U, "V_carriage [m/s]", "m/s"},
		    {PMM_CH_SWAY, F_Y0, "y_PMM [m]", "m"},     {PMM_CH_YAW, F_PSI, "psi_PMM [rad]", "rad"},
		    {PMM_CH_X, F_X, "Fx_total [N]", "N"},      {PMM_CH_Y, F_Y, "Fy_total [N]", "N"},
		    {PMM_CH_N, F_N, "Mz_total [N*m]", "N*m"}};
	for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
		const pmm_check_channel *ch = &cr->ch[want[k].ch];
		CHECK(ch->field == want[k].field && !strcmp(ch->column, want[k].column) &&
			      !strcmp(ch->unit, want[k].unit) && ch->factor == 1.0,
		      "channel %d: field %d '%s' unit '%s' factor %g; expected field %d '%s' '%s'", want[k].ch,
		      ch->field, ch->column, ch->unit, ch->factor, want[k].field, want[k].column, want[k].unit);
		CHECK(!strcmp(ch->unit_from, "header"), "channel %d: unit from %s", want[k].ch, ch->unit_from);
	}
	/* the extra channels resolve to nothing the analysis uses */
	for (int k = 0; k < PMM_CH_COUNT; k++)
		if (k != PMM_CH_TIME && k != PMM_CH_SPEED && k != PMM_CH_SWAY && k != PMM_CH_YAW && k != PMM_CH_X &&
		    k != PMM_CH_Y && k != PMM_CH_N)
			CHECK(cr->ch[k].field == 0, "channel %d took field %d '%s'", k, cr->ch[k].field,
			      cr->ch[k].column);
	CHECK(cr->nrow == (size_t)(DURATION * RATE), "%zu rows", cr->nrow);
	CHECK_REL(cr->rate, RATE, 1e-9);
	CHECK(cr->jitter < 1e-6, "jitter %g", cr->jitter);
	CHECK_REL(cr->duration, DURATION - 1 / RATE, 1e-9);
	pmm_check_report_free(rep);
}

int main(void)
{
	if (test_tmpdir_make(dir, sizeof dir, "daq-1khz"))
		return 1;
	char log[512], ini[512];
	snprintf(log, sizeof log, "%s/c-1khz.csv", dir);
	snprintf(ini, sizeof ini, "%s/c-1khz.ini", dir);
	FILE *f = fopen(ini, "w");
	if (f) {
		fputs("[campaign]\nname = DAQ fixtures: 1 kHz, 600 s, 40 columns, noisy\nforces_include_inertia = yes\n\n"
		      "[ship]\nname = Esso Osaka 1:40\nlpp = 8.125 m\nbeam = 1.325 m\ndraught = 0.545 m\n"
		      "mass = 4875.7 kg\nradius_of_gyration = 2.03125 m\nxg = 0 m\n\n"
		      "[logs]\nheader_line = 3\n\n"
		      "[channels]\ntime = Time\nspeed = V_carriage\nsway = y_PMM\nyaw = psi_PMM\nX = Fx_total\n"
		      "Y = Fy_total\nN = Mz_total\n\n"
		      "[run C]\nfile = c-1khz.csv\nmode = C\nh_T = 11.9\nspeed = 0.5848\nfrequency = 0.3768\n"
		      "sway_amplitude = 0.2\n",
		      f);
		fclose(f);
	}
	pmm_campaign *c = NULL, *cref = NULL;
	if (f && write_log(log) == 0 && (c = test_campaign_load(ini)) != NULL) {
		resolution(c);
		cref = test_campaign_load(PMM_SOURCE_DIR "/testdata/daq/reference.ini");
	}
	pmm_run_result r, ref;
	if (cref && test_run_analyse(c, "C", &r) == PMM_OK && test_run_analyse(cref, "REF", &ref) == PMM_OK) {
		const double q2 = 0.5 * RHO * U * U * L * L, q3 = q2 * L;
		const double n = (double)r.nused, nr = (double)ref.nused;
		/* the noise's standard errors in the prime system, from theory */
		const double sm[3] = {SD_X / q2 / sqrt(n), SD_Y / q2 / sqrt(n), SD_N / q3 / sqrt(n)};
		const double sh[3] = {sm[0] * M_SQRT2, sm[1] * M_SQRT2, sm[2] * M_SQRT2};
		const double amp[3] = {0.5 / sqrt(12), 0.5 / sqrt(12), 2 / sqrt(12)};
		const double rm[3] = {amp[0] / q2 / sqrt(nr), amp[1] / q2 / sqrt(nr), amp[2] / q3 / sqrt(nr)};
		const pmm_component *a[3] = {&r.X, &r.Y, &r.N}, *b[3] = {&ref.X, &ref.Y, &ref.N};
		CHECK(r.nused > 0.9 * DURATION * RATE, "%zu samples used", r.nused);
		CHECK_REL(r.omega, W, 1e-5);
		/* the motion: y0a, v'a, v.'a */
		within("sway amplitude", r.sway_amp, 0.2, SD_Y0 * sqrt(2 / n), 5);
		CHECK_REL(r.v_amp, 0.2 * W / U, 1e-4);
		CHECK_REL(r.vdot_amp, 0.2 * W * W * L / (U * U), 1e-4);
		/* closed form: X' = -0.01; Y'out = Y'v v'a, Y'in = -Y'v. v.'a; N' likewise */
		const double exact[3][3] = {{-0.01, 0, 0},
					    {0, YV * r.v_amp, -YVD * r.vdot_amp},
					    {0, NV * r.v_amp, -NVD * r.vdot_amp}};
		const char *name = "XYN";
		for (int j = 0; j < 3; j++) {
			char what[64];
			snprintf(what, sizeof what, "%c' mean", name[j]);
			within(what, a[j]->mean, exact[j][0], sm[j], 5);
			snprintf(what, sizeof what, "%c' out", name[j]);
			within(what, a[j]->out, exact[j][1], sh[j], 5);
			snprintf(what, sizeof what, "%c' in", name[j]);
			within(what, a[j]->in, exact[j][2], sh[j], 5);
			/* the reference log's harmonics, within both logs' noise */
			const double sr = sqrt(sh[j] * sh[j] + 2 * rm[j] * rm[j]);
			snprintf(what, sizeof what, "%c' mean vs the reference", name[j]);
			within(what, a[j]->mean, b[j]->mean, sqrt(sm[j] * sm[j] + rm[j] * rm[j]), 5);
			snprintf(what, sizeof what, "%c' out vs the reference", name[j]);
			within(what, a[j]->out, b[j]->out, sr, 5);
			snprintf(what, sizeof what, "%c' in vs the reference", name[j]);
			within(what, a[j]->in, b[j]->in, sr, 5);
			/* pmm's standard errors are the theory's */
			CHECK(fabs(a[j]->se_out / sh[j] - 1) < 0.1, "%c' se_out %.3g vs theory %.3g", name[j],
			      a[j]->se_out, sh[j]);
			CHECK(fabs(a[j]->se_mean / sm[j] - 1) < 0.1, "%c' se_mean %.3g vs theory %.3g", name[j],
			      a[j]->se_mean, sm[j]);
		}
		/* noisy per sample, determined in the estimate: ok, not 'snr' */
		CHECK(r.Y.snr < 5, "per-sample snr of Y' %g", r.Y.snr);
		const double a1 = hypot(exact[1][1], exact[1][2]);
		CHECK(fabs(r.Y.snr_estimate / (a1 / sh[1]) - 1) < 0.1, "A1/se of Y' %g vs theory %g",
		      r.Y.snr_estimate, a1 / sh[1]);
		CHECK(!(r.flags & PMM_FLAG_SNR) && r.flags == 0, "flags %#x", r.flags);
		printf("1 kHz log: %zu samples used, Y' snr per sample %.3g, A1/se %.4g; N' %.3g, %.4g\n", r.nused,
		       r.Y.snr, r.Y.snr_estimate, r.N.snr, r.N.snr_estimate);
	}
	pmm_campaign_free(c);
	pmm_campaign_free(cref);
	test_tmpdir_done(dir);
	return CHECK_DONE();
}
