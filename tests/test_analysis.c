/* The run analysis against analytic PMM logs with known answers.
 *
 * Logs are written for a linear model with chosen derivatives: pure sway
 * y0 = ya sin(wt) gives v' = v'a cos(wt), v.' = -v.'a sin(wt), so the
 * hydrodynamic Y' = Y'v v' + Y'v. v.' has out-of-phase (cosine) component
 * Y'v v'a and in-phase (sine) component -Y'v. v.'a (eq. 2); pure yaw with the
 * heading tangent to the path, psi = atan(y0'/U), gives r' and r.' whose first
 * harmonics follow from psi's, so Y'r, Y'r. come back exactly (eq. 3). The
 * dynamometer is taken to sit between mechanism and model, so the logged
 * forces include the model's inertia, which the analysis must remove. The
 * same run logged in other units and with a sign flip must give the same
 * answer. */
#include "analysed.h"
#include "check.h"
#include "tmpdir.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "runread.h"

/* the Esso Osaka model at 1:40 and the paper's V1 and omega */
static const double L = 8.125, B = 1.325, T = 0.545, M = 4875.7, RHO = 1000, U = 0.5848,
		    W = 0.3768, KZZ = 0.25 * 8.125;
/* chosen "true" linear derivatives (deep-water values of Tables 4-5) */
static const double YV = -2090e-5, YVD = -1694e-5, NV = -910e-5, NVD = -28.2e-5;
static const double YR = 816.4e-5, YRD = -87.9e-5, NR = -338.5e-5, NRD = -90.6e-5;

/* a pure-sway run's section at the paper's V1 and omega, after its file */
#define SWAY "mode = C\nh_T = 11.9\nspeed = 0.5848\nfrequency = 0.3768\n"

static char dir[256];

static double gauss(unsigned long *s)
{
	/* Box-Muller on a 64-bit LCG: deterministic and independent of libc */
	double u1, u2;
	*s = *s * 6364136223846793005ul + 1442695040888963407ul;
	u1 = ((*s >> 11) + 0.5) / 9007199254740992.0;
	*s = *s * 6364136223846793005ul + 1442695040888963407ul;
	u2 = ((*s >> 11) + 0.5) / 9007199254740992.0;
	return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

struct logspec {
	const char *name;
	char mode;
	double ya, drift, noise;   /* noise: force sd, N */
	double len_f, ang_f, force_f, moment_f, ysign; /* units of the log: SI value / factor */
	double duration, rate, speed_amp;
	double y_drift;            /* N per second added to Y: a drifting zero */
};

/* Writes one log. Forces: hydrodynamic linear model minus the rigid-body
 * inertia m v., m u r, Iz r. (the dynamometer measures what the mechanism
 * must supply beyond the inertia). */
static void write_log(const struct logspec *g)
{
	char path[512];
	snprintf(path, sizeof path, "%s/%s.csv", dir, g->name);
	FILE *f = fopen(path, "w");
	fprintf(f, "# analytic %c run\ntime,U,y,psi,X,Y,N\n", g->mode);
	unsigned long seed = 12345;
	double q = 0.5 * RHO * U * U;
	double iz = M * KZZ * KZZ;
	size_t n = (size_t)(g->duration * g->rate);
	for (size_t i = 0; i < n; i++) {
		double t = i / g->rate;
		double y = 0, yd = 0, ydd = 0, psi = g->drift, r = 0, rd = 0;
		if (g->mode == 'C' || g->mode == 'D') {
			y = g->ya * sin(W * t);
			yd = g->ya * W * cos(W * t);
			ydd = -g->ya * W * W * sin(W * t);
		}
		double X = -0.01 * q * L * L, Y = 0, N = 0;
		if (g->mode == 'C') {
			double v = yd, vd = ydd;
			Y = q * L * L * (YV * v / U + YVD * vd * L / (U * U)) - M * vd;
			N = q * L * L * L * (NV * v / U + NVD * vd * L / (U * U));
		} else if (g->mode == 'D') {
			/* heading tangent to the path: psi = atan(y'/U), v = 0 */
			psi = atan(yd / U);
			double c2 = 1.0 / (1.0 + (yd / U) * (yd / U));
			r = c2 * ydd / U;
			double yddd = -g->ya * W * W * W * cos(W * t);
			rd = c2 * yddd / U - 2 * c2 * c2 * (yd / U) * (ydd / U) * (ydd / U);
			double u = sqrt(U * U + yd * yd);
			Y = q * L * L * (YR * r * L / U + YRD * rd * L * L / (U * U)) - M * u * r;
			N = q * L * L * L * (NR * r * L / U + NRD * rd * L * L / (U * U)) - iz * rd;
			X += M * 0; /* u. - v r = u. : even in time; left in X */
		} else {
			Y = q * L * L * (-YV * sin(g->drift));  /* v = -U sin(beta) */
			N = q * L * L * L * (-NV * sin(g->drift));
		}
		Y += g->noise * gauss(&seed) + g->y_drift * t;
		N += g->noise * L * gauss(&seed);
		X += g->noise * gauss(&seed);
		fprintf(f, "%.6f,%.9g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t,
			(U + g->speed_amp * cos(W * t)), y / g->len_f, psi / g->ang_f, X / g->force_f,
			g->ysign * Y / g->force_f, N / g->moment_f);
	}
	fclose(f);
}

static void write_campaign(const char *name, const char *channels, const char *runs)
{
	char path[512];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *f = fopen(path, "w");
	fprintf(f, "[campaign]\nname = analytic\nforces_include_inertia = yes\n\n"
		   "[ship]\nlpp = %.17g\nbeam = %.17g\ndraught = %.17g\nmass = %.17g\n"
		   "radius_of_gyration = %.17g\nxg = 0\nscale = 40\n\n[channels]\n%s\n[analysis]\n"
		   "harmonics = 5\n\n%s", L, B, T, M, KZZ, channels, runs);
	fclose(f);
}

static pmm_campaign *load(const char *name)
{
	char path[512];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	return test_campaign_load(path);
}

/* Writes g's log and the campaign ini (channels, runs) beside it, and reads
 * the campaign (NULL after a failed check). */
static pmm_campaign *logged(const struct logspec *g, const char *ini, const char *channels, const char *runs)
{
	write_log(g);
	write_campaign(ini, channels, runs);
	return load(ini);
}

/* The next data row of a log that write_log wrote, into v; 0 at its end. */
static int next_row(FILE *in, double v[7])
{
	char line[512];
	while (fgets(line, sizeof line, in))
		if (line[0] != '#' &&
		    sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6) == 7)
			return 1;
	return 0;
}

/* Pure sway and pure yaw without noise: the linear derivatives come back to
 * the accuracy of the K = 5 fit of the tangent-path heading (about 1e-7). */
static void exact_linear(void)
{
	struct logspec sway = {"sway", 'C', 0.2, 0, 0, 1, 1, 1, 1, 1, 120, 20, 0, 0};
	struct logspec yaw = {"yaw", 'D', 0.2, 0, 0, 1, 1, 1, 1, 1, 120, 20, 0, 0};
	write_log(&sway);
	pmm_campaign *c = logged(&yaw, "exact.ini", "yaw = psi rad\n",
				 "[run S1]\nfile = sway.csv\n" SWAY
				 "sway_amplitude = 0.2\n\n"
				 "[run Y1]\nfile = yaw.csv\nmode = D\nh_T = 11.9\nspeed = 0.5848\nfrequency = 0.3768\n");
	if (!c)
		return;
	pmm_run_result res[2];
	if (test_run_analyse(c, "S1", &res[0]) || test_run_analyse(c, "Y1", &res[1])) {
		pmm_campaign_free(c);
		return;
	}
	CHECK_REL(res[0].omega, W, 1e-9);
	CHECK_REL(res[0].sway_amp, 0.2, 1e-9);
	CHECK_REL(res[0].v_amp, 0.2 * W / U, 1e-9);
	CHECK(res[0].inertia_removed == 1, "inertia removed");
	CHECK_NEAR(res[0].periods, floor((120 - 2 * M_PI / W) / (2 * M_PI / W)), 0);
	pmm_linear lin[4];
	size_t nlin;
	CHECK(pmm_analysis_quicklook(res, 2, lin, 4, &nlin) == PMM_OK && nlin == 1, "one condition");
	CHECK(lin[0].nsway == 1 && lin[0].nyaw == 1, "runs %d %d", lin[0].nsway, lin[0].nyaw);
	CHECK_REL(lin[0].yv, YV, 1e-7);
	CHECK_REL(lin[0].yvd, YVD, 1e-7);
	CHECK_REL(lin[0].nv, NV, 1e-7);
	CHECK_REL(lin[0].nvd, NVD, 1e-6);
	CHECK_REL(lin[0].yr, YR, 1e-6);
	CHECK_REL(lin[0].yrd, YRD, 1e-5);
	CHECK_REL(lin[0].nr, NR, 1e-6);
	CHECK_REL(lin[0].nrd, NRD, 1e-5);
	CHECK(res[0].flags == 0, "sway flags %u", res[0].flags);
	CHECK(res[1].flags == 0, "yaw flags %u", res[1].flags);
	pmm_campaign_free(c);
}

/* The same pure-sway run logged in mm, deg, kN and kN*m with the sway force
 * sign flipped in the log: the channel map's units and factor undo it. */
/* The 0.2 m pure-sway run r gives back its amplitude (to rtol_amp) and, by
 * eq. 2, Y'v = Y'out / v'a, Y'v. = -Y'in / v.'a and N'v = N'out / v'a (to rtol). */
static void sway_derivatives(const pmm_run_result *r, double rtol_amp, double rtol)
{
	CHECK_REL(r->sway_amp, 0.2, rtol_amp);
	CHECK_REL(r->Y.out / r->v_amp, YV, rtol);
	CHECK_REL(-r->Y.in / r->vdot_amp, YVD, rtol);
	CHECK_REL(r->N.out / r->v_amp, NV, rtol);
}

/* The first stroke to port (y0 = -ya sin wt): the phase reference is the
 * measured motion, so the components, and the derivatives, are the same as
 * for a first stroke to starboard. */
static void port_first(void)
{
	struct logspec g = {"sway_port", 'C', -0.2, 0, 0, 1, 1, 1, 1, 1, 120, 20, 0, 0};
	pmm_campaign *c = logged(&g, "port.ini", "yaw = psi rad\n",
				 "[run P1]\nfile = sway_port.csv\n" SWAY);
	pmm_run_result r;
	if (c && test_run_analyse(c, "P1", &r) == PMM_OK)
		sway_derivatives(&r, 1e-9, 1e-7);
	pmm_campaign_free(c);
}

static void units_and_signs(void)
{
	struct logspec g = {"sway_units", 'C', 0.2, 0, 0, 1e-3, M_PI / 180, 1e3, 1e3, -1, 120, 20, 0, 0};
	pmm_campaign *c = logged(&g, "units.ini", "sway = y mm\nyaw = psi deg\nX = X kN\nY = Y kN -1\nN = N kNm\n",
				 "[run S2]\nfile = sway_units.csv\nmode = C\nh_T = 11.9\nspeed = 1.1368 kn\n"
				 "frequency = 0.059969 Hz\n");
	if (!c)
		return;
	CHECK_REL(c->run[0].speed, 1.1368 * 1852 / 3600, 1e-12);
	CHECK_REL(c->run[0].omega, 0.059969 * 2 * M_PI, 1e-12);
	pmm_run_result r;
	if (test_run_analyse(c, "S2", &r) == PMM_OK)
		sway_derivatives(&r, 1e-7, 1e-6);
	pmm_campaign_free(c);
}

/* With noise of sd sigma on each force sample, the components scatter with
 * standard error sigma sqrt(2/n); the recovered values must lie within 5 of
 * the reported standard errors, and those must match the theory within 20 %. */
static void noisy(void)
{
	const double sigma = 2.0; /* N, on forces of about 10 N */
	struct logspec g = {"sway_noisy", 'C', 0.2, 0, sigma, 1, 1, 1, 1, 1, 160, 20, 0, 0};
	pmm_campaign *c = logged(&g, "noisy.ini", "yaw = psi rad\n",
				 "[run S3]\nfile = sway_noisy.csv\n" SWAY);
	if (!c)
		return;
	pmm_run_result r;
	if (test_run_analyse(c, "S3", &r) == PMM_OK) {
		double q = 0.5 * RHO * U * U * L * L;
		double se_theory = sigma / q * sqrt(2.0 / r.nused);
		CHECK(fabs(r.Y.se_out / se_theory - 1) < 0.2, "se %.3g vs theory %.3g", r.Y.se_out, se_theory);
		CHECK(fabs(r.Y.out - YV * r.v_amp) < 5 * r.Y.se_out, "Y'out %.6g vs %.6g (se %.2g)", r.Y.out,
		      YV * r.v_amp, r.Y.se_out);
		CHECK(fabs(r.Y.in + YVD * r.vdot_amp) < 5 * r.Y.se_in, "Y'in %.6g vs %.6g (se %.2g)", r.Y.in,
		      -YVD * r.vdot_amp, r.Y.se_in);
		CHECK(r.Y.snr > 1 && r.Y.snr < 1e6, "snr %g", r.Y.snr);
	}
	pmm_campaign_free(c);
}

/* Static drift: the mean of Y' is -Y'v sin(beta), the drift comes from the
 * yaw channel; and a run declared static that sways is refused. */
static void static_drift(void)
{
	struct logspec g = {"drift", 'A', 0, -6 * M_PI / 180, 0.5, 1, M_PI / 180, 1, 1, 1, 60, 20, 0, 0};
	pmm_campaign *c = logged(&g, "static.ini", "yaw = psi deg\n",
				 "[run A1]\nfile = drift.csv\nmode = A\nh_T = 11.9\nspeed = 0.5848\ndrift = -6\n"
				 "[run A2]\nfile = sway.csv\nmode = A\nh_T = 11.9\nspeed = 0.5848\n");
	if (!c)
		return;
	pmm_run_result r;
	if (test_run_analyse(c, "A1", &r) == PMM_OK) {
		CHECK_REL(r.beta, -6 * M_PI / 180, 1e-9);
		double q = 0.5 * RHO * U * U * L * L;
		CHECK(fabs(r.Y.mean - (-YV * sin(-6 * M_PI / 180))) < 5 * 0.5 / q / sqrt(r.nused),
		      "Y' mean %.6g", r.Y.mean);
		CHECK(r.nused == 1080, "steady window %zu samples (10 %% skipped)", r.nused);
		CHECK(r.flags == 0, "flags %u", r.flags);
	}
	pmm_error e = {0};
	/* the same run with its Y zero drifting 6 N (a fifth of Y) over the minute: flagged;
	 * without the drift (above) the noise alone is not */
	struct logspec gd = g;
	gd.name = "drift_trend";
	gd.y_drift = 6.0 / 60;
	pmm_campaign *ct = logged(&gd, "trend.ini", "yaw = psi deg\n",
				  "[run A3]\nfile = drift_trend.csv\nmode = A\nh_T = 11.9\nspeed = 0.5848\ndrift = -6\n");
	if (ct && test_run_analyse(ct, "A3", &r) == PMM_OK)
		CHECK(r.flags == PMM_FLAG_TREND, "drifting zero: flags %u", r.flags);
	pmm_campaign_free(ct);
	int st = pmm_analysis_run(c, pmm_campaign_find_run(c, "A2"), &r, &e);
	CHECK(st == PMM_EDATA && strstr(e.text, "sway position moves"), "static that sways: %d %s", st, e.text);
	pmm_campaign_free(c);
}

/* The signal-to-noise verdict is the first harmonic over the standard error
 * of its estimate (docs/harmonics.md), not over the per-sample noise: a long
 * 500 Hz log whose per-sample ratio is about 2 determines Y' to a few tenths
 * of a per cent and is ok; a short, slow log as noisy is flagged. Theory:
 * A1 / se(A1) = A1 / (sigma sqrt(2/n)) = per-sample snr * sqrt(n). */
static void snr_verdict(void)
{
	struct logspec fast = {"sway_fast", 'C', 0.2, 0, 30.0, 1, 1, 1, 1, 1, 60, 500, 0, 0};
	struct logspec slow = {"sway_slow", 'C', 0.2, 0, 90.0, 1, 1, 1, 1, 1, 40, 10, 0, 0};
	write_log(&fast);
	pmm_campaign *c = logged(&slow, "snr.ini", "yaw = psi rad\n",
				 "[run F1]\nfile = sway_fast.csv\n" SWAY
				 "[run S1]\nfile = sway_slow.csv\n" SWAY);
	if (!c)
		return;
	pmm_run_result r;
	if (test_run_analyse(c, "F1", &r) == PMM_OK) {
		CHECK(r.Y.snr < 5, "the fast log is noisy per sample: snr %g", r.Y.snr);
		CHECK_REL(r.Y.snr_estimate, r.Y.snr * sqrt((double)r.nused), 0.1);
		CHECK(r.Y.snr_estimate > 100, "A1/se %g", r.Y.snr_estimate);
		CHECK(!(r.flags & PMM_FLAG_SNR), "fast clean-in-the-mean log flagged: %#x", r.flags);
	}
	if (test_run_analyse(c, "S1", &r) == PMM_OK) {
		CHECK(r.Y.snr_estimate < 20, "A1/se %g", r.Y.snr_estimate);
		CHECK(r.flags & PMM_FLAG_SNR, "short noisy log not flagged: %#x", r.flags);
	}
	pmm_campaign_free(c);
}

/* Rewrites the reference log (comma, header time,U,y,psi,X,Y,N) line by
 * line: each variant holds the same digits, so the harmonics must agree. */
static void rewrite_log(const char *from, const char *to, const char *preamble, const char *header,
			char sep, int decimal_comma)
{
	char src[512], dst[512], line[512];
	snprintf(src, sizeof src, "%s/%s", dir, from);
	snprintf(dst, sizeof dst, "%s/%s", dir, to);
	FILE *in = fopen(src, "r"), *out = fopen(dst, "w");
	fputs(preamble, out);
	int first = 1;
	while (fgets(line, sizeof line, in)) {
		if (line[0] == '#')
			continue;
		if (first) {
			first = 0;
			if (header)
				fputs(header, out);
			continue;
		}
		for (char *p = line; *p; p++) {
			if (*p == '.' && decimal_comma)
				*p = ',';
			else if (*p == ',')
				*p = sep;
		}
		fputs(line, out);
	}
	fclose(in);
	fclose(out);
}

/* The layouts of issue 13, on one pure-sway log: (a) a carriage-PMM ASCII
 * export (free-text preamble, no header, blank-separated, columns by
 * number); (b) a European Excel export (BOM, ';', decimal comma); (c) an
 * upper-case header with units in it and the sway in mm; (d) a units row and
 * tabs. Each gives the reference harmonics to 1e-9 relative. */
static void log_layouts(void)
{
	struct logspec g = {"ref", 'C', 0.2, 0, 1.0, 1, 1, 1, 1, 1, 60, 10, 0, 0};
	write_log(&g);
	rewrite_log("ref.csv", "a.txt", "PMM carriage log\nModel 1:40 Esso Osaka\nOperator: J. Doe\n", NULL, ' ', 0);
	rewrite_log("ref.csv", "b.csv", "", "\xEF\xBB\xBFtime;U;y;psi;X;Y;N\n", ';', 1);
	rewrite_log("ref.csv", "d.tsv", "", "time\tU\ty\tpsi\tX\tY\tN\ns\tm/s\tm\trad\tN\tN\tN*m\n", '\t', 0);
	write_campaign("ref.ini", "", "[run R]\nfile = ref.csv\n" SWAY
		       "[run B]\nfile = b.csv\n" SWAY "decimal = ,\n"
		       "[run D]\nfile = d.tsv\n" SWAY "units_row = yes\n");
	write_campaign("a.ini", "time = #1 s\nspeed = #2\nsway = #3 m\nyaw = #4 rad\nX = #5 N\nY = #6 N\nN = #7 N*m\n",
		       "[logs]\nheader_line = 4\nheader = none\nseparator = whitespace\n\n"
		       "[run A]\nfile = a.txt\n" SWAY);
	/* (c): the sway in mm and the header saying so; names in capitals */
	char src[512], dst[512];
	snprintf(src, sizeof src, "%s/ref.csv", dir);
	snprintf(dst, sizeof dst, "%s/c.csv", dir);
	FILE *in = fopen(src, "r"), *out = fopen(dst, "w");
	fputs("TIME (s),U [m/s],y0 [mm],PSI [rad],FX [N],FY [N],MZ/Nm\n", out);
	double row[7];
	while (next_row(in, row))
		fprintf(out, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", row[0], row[1], row[2] * 1e3, row[3],
			row[4], row[5], row[6]);
	fclose(in);
	fclose(out);
	write_campaign("c.ini", "", "[run C]\nfile = c.csv\n" SWAY);
	pmm_campaign *c = load("ref.ini"), *ca = load("a.ini"), *cc = load("c.ini");
	pmm_run_result ref, r;
	if (c && ca && cc && test_run_analyse(c, "R", &ref) == PMM_OK) {
		struct {
			pmm_campaign *c;
			const char *id;
		} v[] = {{ca, "A"}, {c, "B"}, {cc, "C"}, {c, "D"}};
		for (int k = 0; k < 4; k++) {
			if (test_run_analyse(v[k].c, v[k].id, &r) != PMM_OK)
				continue;
			const pmm_component *a[3] = {&ref.X, &ref.Y, &ref.N}, *b[3] = {&r.X, &r.Y, &r.N};
			for (int j = 0; j < 3; j++) {
				CHECK_REL(b[j]->mean, a[j]->mean, 1e-9);
				CHECK_REL(b[j]->in, a[j]->in, 1e-9);
				CHECK_REL(b[j]->out, a[j]->out, 1e-9);
			}
			CHECK_REL(r.sway_amp, ref.sway_amp, 1e-9);
			CHECK(r.nused == ref.nused, "%s: %zu samples used, reference %zu", v[k].id, r.nused, ref.nused);
		}
	}
	/* (c) matched its names ignoring case and says so */
	if (cc && test_run_analyse(cc, "C", &r) == PMM_OK)
		CHECK(strstr(r.note, "'TIME (s)'") && strstr(r.note, "ignoring case"), "note: %s", r.note);
	pmm_campaign_free(c);
	pmm_campaign_free(ca);
	pmm_campaign_free(cc);
}

/* Fixture (d) of issue 13: a dynamometer of two sway gauges in kgf, 1.85 m
 * fore and aft of its reference point, which lies 0.1 m forward of midship;
 * the gauges and the X gauge carry zero offsets, measured by a separate zero
 * run (or by 5 s at rest before the run). With Y = Y1 + Y2 and
 * N = 1.85 Y1 - 1.85 Y2 about the dynamometer, moved to the origin by
 * N + 0.1 Y, the harmonics are the reference log's. */
static void gauges_and_zeros(void)
{
	const double a = 1.85, xd = 0.1, kgf = 9.80665, z[3] = {0.8, -1.3, 2.1}; /* kgf: X, Y1, Y2 */
	struct logspec g = {"gref", 'C', 0.2, 0, 0.0, 1, 1, 1, 1, 1, 60, 10, 0, 0};
	write_log(&g);
	char src[512], dst[512], zp[512], wp[512];
	snprintf(src, sizeof src, "%s/gref.csv", dir);
	snprintf(dst, sizeof dst, "%s/gauges.csv", dir);
	snprintf(zp, sizeof zp, "%s/zero.csv", dir);
	snprintf(wp, sizeof wp, "%s/gauges_rest.csv", dir);
	FILE *in = fopen(src, "r"), *out = fopen(dst, "w"), *zf = fopen(zp, "w"), *wf = fopen(wp, "w");
	const char *head = "time,U,y,psi,Fx_kgf,Y_fore,Y_aft\n";
	fputs(head, out);
	fputs(head, zf);
	fputs(head, wf);
	for (int i = 0; i < 50; i++) {
		fprintf(zf, "%.6f,0,0,0,%.10g,%.10g,%.10g\n", i * 0.1, z[0], z[1], z[2]);
		fprintf(wf, "%.6f,0,0,0,%.10g,%.10g,%.10g\n", -5.0 + i * 0.1, z[0], z[1], z[2]);
	}
	double v[7];
	while (next_row(in, v)) {
		double Y = v[5], Nd = v[6] - xd * Y;  /* about the dynamometer */
		double y1 = (Y + Nd / a) / 2, y2 = (Y - Nd / a) / 2;
		for (int k = 0; k < 2; k++)
			fprintf(k ? wf : out, "%.6f,%.9g,%.10g,%.10g,%.12g,%.12g,%.12g\n", v[0], v[1], v[2], v[3],
				v[4] / kgf + z[0], y1 / kgf + z[1], y2 / kgf + z[2]);
	}
	fclose(in);
	fclose(out);
	fclose(zf);
	fclose(wf);
	write_campaign("gref.ini", "", "[run R]\nfile = gref.csv\n" SWAY);
	write_campaign("gauges.ini", "X = Fx_kgf kgf\nY = Y1 + Y2\nN = 1.85*Y1 - 1.85*Y2\n",
		       "[gauges]\nY1 = Y_fore kgf\nY2 = Y_aft kgf\n\n[preprocess]\ndynamometer_x = 0.1 m\nzero = zero.csv\n\n"
		       "[run G]\nfile = gauges.csv\n" SWAY
		       "[run W]\nfile = gauges_rest.csv\n" SWAY
		       "zero_window = -5 -0.05\n");
	pmm_campaign *c = load("gref.ini"), *cg = load("gauges.ini");
	pmm_run_result ref, r;
	if (c && cg && test_run_analyse(c, "R", &ref) == PMM_OK) {
		const char *ids[2] = {"G", "W"};
		for (int k = 0; k < 2; k++) {
			if (test_run_analyse(cg, ids[k], &r) != PMM_OK)
				continue;
			const pmm_component *p[3] = {&ref.X, &ref.Y, &ref.N}, *q[3] = {&r.X, &r.Y, &r.N};
			for (int j = 0; j < 3; j++) {
				/* the gauges were written to 12 digits */
				CHECK_NEAR(q[j]->mean, p[j]->mean, 1e-9 * fabs(p[j]->out) + 1e-12);
				CHECK_REL(q[j]->in, p[j]->in, 1e-7);
				CHECK_REL(q[j]->out, p[j]->out, 1e-7);
			}
			CHECK(r.nused == ref.nused, "%s: %zu samples, reference %zu", ids[k], r.nused, ref.nused);
			CHECK(strstr(r.note, k ? "zero readings over -5--0.05 s (50 samples) subtracted"
					       : "zero run") && strstr(r.note, "N = N_meas + x Y"),
			      "note: %s", r.note);
		}
	}
	pmm_campaign_free(c);
	pmm_campaign_free(cg);
}

/* The zero-phase low-pass ([preprocess] lowpass): a second-order
 * Butterworth by the bilinear transform, run forward and backward, has the
 * gain 1/(1 + (tan(pi f/fs)/tan(pi fc/fs))^4) and no phase shift, so a sine
 * comes out as the same sine times that gain (checked sample by sample away
 * from the ends, where the reflection padding settles). Then a campaign run
 * filtered at 2 Hz and decimated by 2 keeps its first harmonics within the
 * noise, and says so in its note. */
static void lowpass_filter(void)
{
	const double fs = 100, fc = 2;
	const size_t n = 6000;
	double *x = malloc(n * sizeof *x), *w = malloc(3 * n * sizeof *w);
	const double freqs[] = {0.3, 1.0, 2.0, 4.0, 10.0};
	for (int k = 0; k < 5; k++) {
		double f = freqs[k], r = tan(M_PI * f / fs) / tan(M_PI * fc / fs), g = 1.0 / (1.0 + r * r * r * r);
		for (size_t i = 0; i < n; i++)
			x[i] = sin(2 * M_PI * f * i / fs + 0.3);
		pmm_lowpass_zero_phase(x, n, fc, fs, w);
		double worst = 0;
		for (size_t i = n / 4; i < 3 * n / 4; i++) {
			double d = fabs(x[i] - g * sin(2 * M_PI * f * i / fs + 0.3));
			if (d > worst)
				worst = d;
		}
		CHECK(worst < 1e-6, "f = %g Hz: gain %g, worst deviation %g", f, g, worst);
	}
	/* a constant passes unchanged, ends included */
	for (size_t i = 0; i < n; i++)
		x[i] = 3.25;
	pmm_lowpass_zero_phase(x, n, fc, fs, w);
	CHECK(fabs(x[0] - 3.25) < 1e-12 && fabs(x[n - 1] - 3.25) < 1e-12, "constant: %g .. %g", x[0], x[n - 1]);
	free(x);
	free(w);

	struct logspec g = {"lp", 'C', 0.2, 0, 3.0, 1, 1, 1, 1, 1, 60, 10, 0, 0};
	write_log(&g);
	write_campaign("lp.ini", "", "[run R]\nfile = lp.csv\n" SWAY);
	write_campaign("lpf.ini", "", "[preprocess]\nlowpass = 2 Hz\ndecimate = 2\n\n"
		       "[run F]\nfile = lp.csv\n" SWAY);
	pmm_campaign *c = load("lp.ini"), *cf = load("lpf.ini");
	pmm_run_result ref, r;
	if (c && cf && test_run_analyse(c, "R", &ref) == PMM_OK && test_run_analyse(cf, "F", &r) == PMM_OK) {
		CHECK(fabs(r.Y.out - ref.Y.out) < 2 * ref.Y.se_out, "Y'out %g vs %g (se %g)", r.Y.out, ref.Y.out, ref.Y.se_out);
		CHECK(fabs(r.Y.in - ref.Y.in) < 2 * ref.Y.se_in, "Y'in %g vs %g (se %g)", r.Y.in, ref.Y.in, ref.Y.se_in);
		CHECK(fabs(r.N.out - ref.N.out) < 2 * ref.N.se_out, "N'out %g vs %g", r.N.out, ref.N.out);
		CHECK(r.Y.sd < ref.Y.sd, "filtered residual %g not below %g", r.Y.sd, ref.Y.sd);
		CHECK(r.nused * 2 <= ref.nused + 2, "decimated: %zu of %zu", r.nused, ref.nused);
		CHECK(strstr(r.note, "zero-phase low-pass at 2 Hz") && strstr(r.note, "decimated by 2"), "note: %s", r.note);
	}
	pmm_campaign_free(c);
	pmm_campaign_free(cf);
}

int main(void)
{
	static check_step *const steps[] = {exact_linear, units_and_signs, port_first, noisy, static_drift,
					    snr_verdict, log_layouts, gauges_and_zeros, lowpass_filter};
	return test_tmpdir_main(dir, sizeof dir, "analysis", CHECK_STEPS(steps));
}
