/* The channel checks of the run analysis (lib/analysis_quality.c,
 * docs/harmonics.md "Broken channels"), against theory and on synthesised
 * noisy runs:
 * - the spike test on Gaussian residuals: a residual beyond 10 robust sd has
 *   probability 1.5e-23 per sample, so no clean record may trip it, while a
 *   single spike of 15 noise sd is always found, at its sample (one of 12 sd
 *   unless the noise at its sample takes 2 sd off it: 2.3 % of the time);
 * - a quantised channel (noise below one step: MAD 0) with a one-step
 *   flicker is clean, a jump of 20 steps is a spike; a channel on one value
 *   with one jump has it found; an exactly constant channel is clean;
 * - analysed runs (static drift and pure sway, 10 Hz, two minutes, Gaussian
 *   noise on every channel, 20 seeds each): no false alarm; the same runs
 *   with one spike of 15 noise sd in X are all flagged `spike`, with the
 *   channel and the time in the reason; a yaw run's rudder channel with one
 *   spike; a static drift run with its forces all 0 is `dead`; a sway run
 *   whose Y is frozen is `dead`; a force of 1e300 gives `nonfinite`. */
#include "check.h"
#include "noise.h"
#include "tmpdir.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>

#include "analysis_quality.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[256];

static const double U = 0.5848, W = 0.3768, L = 8.125;

/* ---- the spike test against theory ---- */

static void gaussian_residuals(void)
{
	enum { n = 5000, trials = 40 };
	double *x = malloc(n * sizeof *x);
	unsigned long s = 99;
	double worst = 0;
	int false_alarms = 0, found = 0, found12 = 0, at_right = 0;
	for (int k = 0; k < trials; k++) {
		for (size_t i = 0; i < n; i++)
			x[i] = 3.0 * test_gauss(&s);  /* sd 3 */
		pmm_spike sp;
		CHECK(pmm_quality_spike(x, x, n, &sp) == PMM_OK, "spike test");
		false_alarms += sp.found;
		worst = fmax(worst, sp.dev / sp.scale);
		/* the robust scale estimates the sd: 1.4826 MAD within 5 % at n = 5000 */
		CHECK(fabs(sp.scale / 3.0 - 1) < 0.05, "robust sd %.4g for sd 3", sp.scale);
		/* a spike on top of the noise: of 12 sd, found unless the noise at
		 * its sample takes more than 2 sd off it (2.3 %); of 15 sd, always */
		size_t j = (size_t)(k * 97 + 13) % n;
		double keep = x[j];
		x[j] += (k % 2 ? 1 : -1) * 12 * 3.0;
		CHECK(pmm_quality_spike(x, x, n, &sp) == PMM_OK, "spike test");
		found12 += sp.found;
		x[j] = keep + (k % 2 ? 1 : -1) * 15 * 3.0;
		CHECK(pmm_quality_spike(x, x, n, &sp) == PMM_OK, "spike test");
		found += sp.found;
		at_right += sp.found && sp.at == j;
	}
	CHECK(false_alarms == 0, "%d false alarms in %d clean records of %d samples", false_alarms, trials, n);
	CHECK(worst < PMM_SPIKE_LIMIT, "largest clean residual %.3g robust sd", worst);
	CHECK(found == trials && at_right == trials, "15-sd spike found %d/%d, at its sample %d", found,
	      trials, at_right);
	CHECK(found12 >= trials * 9 / 10, "12-sd spike found %d/%d", found12, trials);
	printf("gaussian residuals: %d x %d samples, 0 false alarms (largest %.2f robust sd, limit %g); "
	       "a spike of 12 sd found %d/%d, of 15 sd %d/%d\n", trials, n, worst, PMM_SPIKE_LIMIT, found12,
	       trials, found, trials);
	free(x);
}

static void quantised_and_constant(void)
{
	enum { n = 400 };
	double x[n];
	pmm_spike sp;
	/* a quantised channel: 5.000 with a one-step (0.001) flicker on every 7th sample */
	for (size_t i = 0; i < n; i++)
		x[i] = 5.0 + (i % 7 == 0 ? 0.001 : 0);
	pmm_quality_spike(x, x, n, &sp);
	CHECK(!sp.found, "one-step flicker taken for a spike (%.3g / %.3g)", sp.dev, sp.scale);
	x[200] = 5.02;
	pmm_quality_spike(x, x, n, &sp);
	CHECK(sp.found && sp.at == 200, "20-step jump of a quantised channel: found %d at %zu", sp.found, sp.at);
	/* one value throughout, then one jump */
	for (size_t i = 0; i < n; i++)
		x[i] = 0.0;
	pmm_quality_spike(x, x, n, &sp);
	CHECK(!sp.found, "an exactly constant channel has no spike");
	x[123] = 0.5;
	pmm_quality_spike(x, x, n, &sp);
	CHECK(sp.found && sp.at == 123, "the jump of a constant channel: found %d at %zu", sp.found, sp.at);
	/* a residual that overflows: the largest sample is named */
	for (size_t i = 0; i < n; i++)
		x[i] = sin(0.1 * (double)i);
	double e[n];
	memcpy(e, x, sizeof e);
	x[77] = 1e308;
	e[77] = INFINITY;
	pmm_quality_spike(x, e, n, &sp);
	CHECK(sp.found && sp.at == 77 && isinf(sp.dev), "overflowing residual: %d at %zu", sp.found, sp.at);
}

/* ---- analysed runs ---- */

struct fault {
	double spike_x;      /* added to X at t = 40 s, in noise sd */
	double spike_rudder; /* added to the rudder at t = 40 s, deg */
	double spike_speed;  /* added to the carriage speed at t = 40 s, m/s */
	int dead;            /* every force 0 */
	int freeze_y;        /* Y held at its first value */
	double big;          /* a force sample set to this at t = 40 s (0: none) */
};

/* A 10 Hz, 120 s log of mode A (drift 8 deg) or C (sway 0.1 m), or D (yaw
 * with the heading tangent to the path), with Gaussian noise on every
 * channel: X sd 0.2 N, Y sd 0.5 N, N sd 2 N m, speed 0.5 mm/s, sway 0.1 mm,
 * yaw 0.01 deg, rudder 0.05 deg. */
static void write_run(const char *name, char mode, unsigned long seed, const struct fault *f)
{
	char path[512];
	snprintf(path, sizeof path, "%s/%s.csv", dir, name);
	FILE *o = fopen(path, "w");
	fprintf(o, "time,U,y,psi,delta,X,Y,N\n");
	unsigned long s = seed;
	double y0 = NAN;
	for (int i = 0; i < 1200; i++) {
		double t = i / 10.0, y = 0, psi = 8 * M_PI / 180, X = -16, Y = 400, N = 800;
		if (mode == 'C' || mode == 'D') {
			y = 0.1 * sin(W * t);
			double v = 0.1 * W * cos(W * t);
			psi = mode == 'D' ? atan(v / U) : 0;
			X = -16 + 3 * cos(2 * W * t);
			Y = -300 * v / U * 10 + 40 * sin(W * t);
			N = -900 * v / U * 10 + 60 * sin(W * t);
		}
		X += 0.2 * test_gauss(&s);
		Y += 0.5 * test_gauss(&s);
		N += 2.0 * test_gauss(&s);
		double delta = 0.05 * test_gauss(&s), u = U + 0.0005 * test_gauss(&s);
		if (i == 400) {
			u += f->spike_speed;
			X += f->spike_x * 0.2;
			delta += f->spike_rudder;
			if (f->big)
				Y = f->big;
		}
		if (f->dead)
			X = Y = N = 0;
		if (f->freeze_y) {
			if (isnan(y0))
				y0 = Y;
			Y = y0;
		}
		fprintf(o, "%.1f,%.6f,%.6f,%.6f,%.4f,%.6g,%.6g,%.6g\n", t, u,
			y + 1e-4 * test_gauss(&s), (psi + 1.745e-4 * test_gauss(&s)) * 180 / M_PI, delta, X, Y, N);
	}
	fclose(o);
}

static pmm_campaign *campaign(const char *runs)
{
	char path[512];
	snprintf(path, sizeof path, "%s/campaign.ini", dir);
	FILE *f = fopen(path, "w");
	fprintf(f, "[campaign]\nname = quality\n\n[ship]\nlpp = %g\nbeam = 1.325\ndraught = 0.545\n"
		   "mass = 4875.7\nradius_of_gyration = 2.03\n\n[channels]\nyaw = psi deg\nrudder = delta deg\n\n%s",
		L, runs);
	fclose(f);
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	CHECK(pmm_campaign_read(path, &c, &e) == PMM_OK, "campaign: %s", e.text);
	return c;
}

static void run_section(char *buf, size_t size, const char *id, char mode)
{
	size_t k = strlen(buf);
	if (mode == 'A')
		snprintf(buf + k, size - k, "[run %s]\nfile = %s.csv\nmode = A\nh_T = 11.9\nspeed = %g\ndrift = 8\n\n",
			 id, id, U);
	else
		snprintf(buf + k, size - k, "[run %s]\nfile = %s.csv\nmode = %c\nh_T = 11.9\nspeed = %g\n"
			 "frequency = %g\n\n", id, id, mode, U, W);
}

static void analysed_runs(void)
{
	enum { seeds = 20 };
	const char modes[3] = {'A', 'C', 'D'};
	static char runs[64 * 1024];
	runs[0] = '\0';
	char id[32];
	const struct fault none = {0}, spike = {.spike_x = 15};
	for (int m = 0; m < 3; m++)
		for (int k = 0; k < seeds; k++) {
			snprintf(id, sizeof id, "%c%02d", modes[m], k);
			write_run(id, modes[m], 1000u + (unsigned)(100 * m + k), &none);
			run_section(runs, sizeof runs, id, modes[m]);
			snprintf(id, sizeof id, "%c%02ds", modes[m], k);
			write_run(id, modes[m], 1000u + (unsigned)(100 * m + k), &spike);
			run_section(runs, sizeof runs, id, modes[m]);
		}
	const struct fault rudder = {.spike_rudder = 5}, speed = {.spike_speed = 0.05}, dead = {.dead = 1},
			   frozen = {.freeze_y = 1}, big = {.big = 1e300};
	write_run("Drudder", 'D', 7, &rudder);
	run_section(runs, sizeof runs, "Drudder", 'D');
	write_run("Cspeed", 'C', 7, &speed);
	run_section(runs, sizeof runs, "Cspeed", 'C');
	write_run("Adead", 'A', 7, &dead);
	run_section(runs, sizeof runs, "Adead", 'A');
	write_run("Cfrozen", 'C', 7, &frozen);
	run_section(runs, sizeof runs, "Cfrozen", 'C');
	write_run("Aoverflow", 'A', 7, &big);
	run_section(runs, sizeof runs, "Aoverflow", 'A');
	pmm_campaign *c = campaign(runs);
	if (!c)
		return;
	int clean = 0, alarms = 0, spiked = 0, caught = 0;
	for (size_t i = 0; i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		pmm_run_result res;
		pmm_error e = {0};
		int st = pmm_analysis_run(c, r, &res, &e);
		CHECK(st == PMM_OK, "run %s: %s", r->id, e.text);
		if (st != PMM_OK)
			continue;
		size_t len = strlen(r->id);
		if (len == 3) {
			clean++;
			alarms += res.flags != 0;
			CHECK(res.flags == 0 && !res.quality[0], "clean run %s flagged %u: %s", r->id, res.flags,
			      res.quality);
		} else if (len == 4) {
			spiked++;
			caught += (res.flags & PMM_FLAG_SPIKE) != 0;
			CHECK(res.flags == PMM_FLAG_SPIKE && strstr(res.quality, "spike in X at t = 40 s"),
			      "run %s with a 15 sd spike in X: flags %u, '%s'", r->id, res.flags, res.quality);
		} else if (!strcmp(r->id, "Drudder")) {
			CHECK(res.flags == PMM_FLAG_SPIKE && strstr(res.quality, "spike in the rudder angle at t = 40 s"),
			      "rudder spike in a yaw run: %u '%s'", res.flags, res.quality);
		} else if (!strcmp(r->id, "Cspeed")) {
			CHECK(res.flags == PMM_FLAG_SPIKE && strstr(res.quality, "spike in the speed at t = 40 s"),
			      "a 5 cm/s speed glitch in a sway run: %u '%s'", res.flags, res.quality);
		} else if (!strcmp(r->id, "Adead")) {
			CHECK(res.flags == PMM_FLAG_DEAD && strstr(res.quality, "Y is 0 in all") &&
				      strstr(res.quality, "N is 0 in all"),
			      "dead dynamometer: %u '%s'", res.flags, res.quality);
		} else if (!strcmp(r->id, "Cfrozen")) {
			CHECK((res.flags & PMM_FLAG_DEAD) && strstr(res.quality, "predicts an oscillation"),
			      "frozen Y in pure sway: %u '%s'", res.flags, res.quality);
		} else if (!strcmp(r->id, "Aoverflow")) {
			CHECK((res.flags & PMM_FLAG_NONFINITE) && (res.flags & PMM_FLAG_SPIKE) &&
				      strstr(res.quality, "spike in Y at t = 40 s: 1e+300 N"),
			      "force of 1e300: %u '%s'", res.flags, res.quality);
		}
	}
	/* an uncertainty's 1 deg offset laid on the rudder reading of a static
	 * drift run is not a rudder angle the run carries: judged as logged */
	const pmm_run *a0 = pmm_campaign_find_run(c, "A00");
	pmm_run_log *lg = NULL;
	pmm_error e = {0};
	if (a0 && pmm_analysis_log_read(c, a0, &lg, &e) == PMM_OK) {
		pmm_run_perturbation pt = {0};
		pt.offset[PMM_CH_RUDDER] = M_PI / 180;
		pmm_run_result res;
		int st = pmm_analysis_run_log(c, a0, lg, &pt, &res, &e);
		CHECK(st == PMM_OK && fabs(res.delta - M_PI / 180) < 1e-3, "rudder offset 1 deg: %d %s", st,
		      st ? e.text : "");
		pmm_analysis_log_free(lg);
	}
	CHECK(clean == 3 * seeds && alarms == 0, "%d false alarms in %d clean runs", alarms, clean);
	CHECK(spiked == 3 * seeds && caught == spiked, "15 sd spike in X caught in %d of %d runs", caught, spiked);
	printf("analysed runs (A, C, D; 10 Hz, 120 s): %d false alarms in %d clean runs; a 15 sd spike in X "
	       "caught in %d of %d\n", alarms, clean, caught, spiked);
	pmm_campaign_free(c);
}

int main(void)
{
	static check_step *const steps[] = {gaussian_residuals, quantised_and_constant, analysed_runs};
	return test_tmpdir_main(dir, sizeof dir, "quality", CHECK_STEPS(steps));
}
