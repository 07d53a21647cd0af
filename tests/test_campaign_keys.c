/* The [analysis] keys of a campaign file (docs/campaign-format.md), read
 * through lib/campaign.c's key table: each key lands in its field of
 * pmm_analysis_opts in SI (units converted as the unit table says: 2 cm is
 * 0.02 m, 0.5 deg is pi/360 rad, 1 min is 60 s), the range ends are where
 * the format says (harmonics 1..8 whole, frequency_search in (0, 0.5),
 * max_step_ratio > 1, the rest >= 0), and a value outside or an unknown key
 * is refused with the key's message at the right line. The shipped Esso
 * Osaka campaign file is the base; its [analysis] section is replaced. */
#include "check.h"
#include "tmpdir.h"

#include <pmm/campaign.h>

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#ifndef PMM_SOURCE_DIR
#define PMM_SOURCE_DIR "."
#endif

static char dir[512], base[1 << 16];

/* Reads the base campaign with `lines` as its [analysis] section. */
static int read_with(const char *lines, pmm_campaign **c, pmm_error *err)
{
	char path[600];
	snprintf(path, sizeof path, "%s/campaign.ini", dir);
	FILE *f = fopen(path, "w");
	if (!f)
		return -1;
	const char *a = strstr(base, "[analysis]\n");
	fwrite(base, 1, (size_t)(a - base), f);
	fprintf(f, "[analysis]\n%s\n", lines);
	const char *next = strstr(a + 1, "\n[");
	if (next)
		fputs(next + 1, f);
	fclose(f);
	return pmm_campaign_read(path, c, err);
}

static void accept(const char *lines, size_t offset_check, double want, int is_int)
{
	pmm_campaign *c = NULL;
	pmm_error err = {0};
	int st = read_with(lines, &c, &err);
	CHECK(st == PMM_OK, "'%s' refused: %s", lines, err.text);
	if (st != PMM_OK)
		return;
	const char *a = (const char *)&c->analysis;
	double got = is_int ? *(const int *)(const void *)(a + offset_check)
			    : *(const double *)(const void *)(a + offset_check);
	CHECK(fabs(got - want) <= 1e-12 * fmax(1, fabs(want)), "'%s': field %.17g, expected %.17g", lines, got,
	      want);
	pmm_campaign_free(c);
}

static void refuse(const char *lines, const char *text)
{
	pmm_campaign *c = NULL;
	pmm_error err = {0};
	int st = read_with(lines, &c, &err);
	CHECK(st == PMM_EPARSE, "'%s' accepted (status %d)", lines, st);
	CHECK(strstr(err.text, text) != NULL, "'%s': message '%s', expected '%s'", lines, err.text, text);
	CHECK(err.line == 38, "'%s': error at line %ld, expected 38", lines, err.line);
	if (st == PMM_OK)
		pmm_campaign_free(c);
}

int main(void)
{
	char src[600];
	snprintf(src, sizeof src, "%s/testdata/esso-osaka/campaign/campaign.ini", PMM_SOURCE_DIR);
	FILE *f = fopen(src, "r");
	CHECK(f != NULL, "cannot open %s", src);
	if (!f)
		return CHECK_DONE();
	size_t n = fread(base, 1, sizeof base - 1, f);
	fclose(f);
	base[n] = '\0';
	/* the runs list, given by absolute path: the copy lives elsewhere */
	char runs[700], *r = strstr(base, "runs = runs.csv\n");
	CHECK(r != NULL && strstr(base, "[analysis]\n") != NULL, "the base campaign changed shape");
	if (!r)
		return CHECK_DONE();
	snprintf(runs, sizeof runs, "runs = %s/testdata/esso-osaka/campaign/runs.csv\n%s", PMM_SOURCE_DIR,
		 r + strlen("runs = runs.csv\n"));
	snprintf(r, sizeof base - (size_t)(r - base), "%s", runs);
	if (test_tmpdir_make(dir, sizeof dir, "campaign_keys"))
		return 1;

#define OFF(field) offsetof(pmm_analysis_opts, field)
	accept("harmonics = 8", OFF(harmonics), 8, 1);
	accept("harmonics = 1", OFF(harmonics), 1, 1);
	accept("skip_periods = 0", OFF(skip_periods), 0, 0);
	accept("skip_periods = 2.5", OFF(skip_periods), 2.5, 0);
	accept("whole_periods = no", OFF(whole_periods), 0, 1);
	accept("frequency_search = 0.25", OFF(frequency_search), 0.25, 0);
	accept("max_frequency_error = 0", OFF(max_frequency_error), 0, 0);
	accept("min_snr = 3", OFF(min_snr), 3, 0);
	accept("max_higher_share = 0.2", OFF(max_higher_share), 0.2, 0);
	accept("max_step_ratio = 1.5", OFF(max_step_ratio), 1.5, 0);
	accept("max_trend = 0.05", OFF(max_trend), 0.05, 0);
	accept("steady_skip = 10 %", OFF(steady_skip), 0.1, 0);
	accept("steady_skip = 10 %", OFF(steady_skip_fraction), 1, 1);
	accept("steady_skip = 1 min", OFF(steady_skip), 60, 0);
	accept("steady_skip = 7", OFF(steady_skip_fraction), 0, 1);
	accept("static_sway_tolerance = 2 cm", OFF(static_sway_tol), 0.02, 0);
	accept("static_yaw_tolerance = 0.5", OFF(static_yaw_tol), 0.5 * M_PI / 180, 0);

	refuse("harmonics = 9", "expected a whole number from 1 to 8");
	refuse("harmonics = 0", "expected a whole number from 1 to 8");
	refuse("harmonics = 2.5", "expected a whole number from 1 to 8");
	refuse("skip_periods = -1", "expected a number >= 0");
	refuse("frequency_search = 0.5", "expected a number in (0, 0.5)");
	refuse("frequency_search = 0", "expected a number in (0, 0.5)");
	refuse("max_step_ratio = 1", "expected a number > 1");
	refuse("min_snr = -0.1", "expected a number >= 0");
	refuse("steady_skip = 100 %", "expected a duration");
	refuse("steady_skip = 5 parsec", "expected a duration");
	refuse("static_sway_tolerance = 2 lb", "static_sway_tolerance");
	refuse("whole_periods = maybe", "whole_periods");
	refuse("bogus = 1", "unknown key 'bogus' in [analysis] (known keys: harmonics, skip_periods, whole_periods, "
			    "frequency_search, max_frequency_error, min_snr, max_higher_share, max_step_ratio, "
			    "steady_skip, max_trend, static_sway_tolerance, static_yaw_tolerance)");
	test_tmpdir_done(dir);
	return CHECK_DONE();
}
