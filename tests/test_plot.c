/* Tests of lib/plot*: the figure API's failure paths; SVG output with one
 * <g class="pmm-series"> per series and nothing on stdout; ranges PLplot
 * cannot tick (which make it exit the process) tamed; and the fit plots'
 * model values against the paper's first-harmonic formulas (eqs. 2-3 and
 * docs/harmonics.md): in pure sway v' = v'a cos wt gives Y'out = Y'v v'a +
 * 3/4 Y'vvv v'a^3 and Y'in = -Y'v. v.'a; in pure yaw Y'out = -Y'r r'a and
 * Y'in = -Y'r. r.'a; in static drift Y' = -Y'v sin(beta). A run whose forces
 * are exactly those must have zero residual. */
#include "check.h"
#include "tmpdir.h"
#include "plot_private.h"

#include <pmm/plot.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)

static char tmpdir[256];

static void tmp_path(char *buf, size_t size, const char *name)
{
	snprintf(buf, size, "%s/%s", tmpdir, name);
}

static size_t count_in_file(const char *path, const char *needle)
{
	FILE *f = fopen(path, "r");
	if (!f)
		return 0;
	char line[4096];
	size_t n = 0;
	while (fgets(line, sizeof line, f))
		for (const char *s = line; (s = strstr(s, needle)); s++)
			n++;
	fclose(f);
	return n;
}

static void test_api_failures(void)
{
	CHECK(pmm_plot_new(0, 1) == NULL, "0 rows");
	CHECK(pmm_plot_new(9, 1) == NULL, "9 rows");
	pmm_plot_free(NULL);
	pmm_plot *p = pmm_plot_new(1, 2);
	CHECK(p != NULL, "alloc");
	pmm_plot_axes a;
	pmm_plot_axes_default(&a);
	CHECK(pmm_plot_set_axes(p, 0, &a) == PMM_EINVAL, "axes without labels");
	a.xlabel = "x [m]";
	a.ylabel = "y [m]";
	CHECK(pmm_plot_set_axes(p, 2, &a) == PMM_EINVAL, "panel out of range");
	a.xmin = 1;
	a.xmax = 0;
	CHECK(pmm_plot_set_axes(p, 0, &a) == PMM_EINVAL, "reversed range");
	double x[2] = {0, 1}, y[2] = {0, 1};
	CHECK(pmm_plot_add_series(p, 0, "s", x, y, 2, 0, 0) == PMM_EINVAL, "no draw mode");
	CHECK(pmm_plot_add_series(p, 0, "s", NULL, y, 2, PMM_PLOT_LINE, 0) == PMM_EINVAL, "no x");
	CHECK(pmm_plot_set_size(p, 10, 10) == PMM_EINVAL, "tiny size");
	CHECK(pmm_plot_set_row_weight(p, 0, 0) == PMM_EINVAL, "zero weight");
	/* a panel with series but no axes is refused before PLplot sees it */
	CHECK(pmm_plot_add_series(p, 1, "s", x, y, 2, PMM_PLOT_LINE, 0) == PMM_OK, "series");
	char path[512];
	pmm_error err = {0};
	tmp_path(path, sizeof path, "noaxes.svg");
	CHECK(pmm_plot_write(p, path, &err) == PMM_EINVAL, "no axes: %s", err.text);
	tmp_path(path, sizeof path, "x.jpg");
	CHECK(pmm_plot_write(p, path, &err) == PMM_ENOTFOUND, "unknown extension");
	tmp_path(path, sizeof path, "no/such/dir.svg");
	CHECK(pmm_plot_set_axes(p, 1, &(pmm_plot_axes){"x", "y", NULL, NAN, NAN, NAN, NAN, 0, 0, 0}) == PMM_OK,
	      "axes");
	CHECK(pmm_plot_write(p, path, &err) == PMM_EIO, "missing directory: %d", err.code);
	CHECK(pmm_plot_format_of_path("a.SVG") == PMM_PLOT_SVG && pmm_plot_format_of_path("a.svgz") < 0,
	      "formats");
	CHECK(pmm_plot_device(PMM_PLOT_SVG) && !strcmp(pmm_plot_device(PMM_PLOT_SVG), "svg"), "svg device");
	pmm_plot_free(p);
}

/* Writes p to name with stdout captured; returns the status and the number
 * of bytes PLplot (or anyone) wrote to stdout meanwhile. */
static int write_quietly(pmm_plot *p, const char *path, long *stdout_bytes)
{
	char cap[512];
	tmp_path(cap, sizeof cap, "stdout.txt");
	fflush(stdout);
	int saved = dup(1);
	FILE *f = fopen(cap, "w");
	dup2(fileno(f), 1);
	pmm_error err = {0};
	pmm_error_clear(&err);
	int st = pmm_plot_write(p, path, &err);
	fflush(stdout);
	if (st != PMM_OK)
		fprintf(stderr, "write %s: %s [%s]\n", path, err.text, pmm_plot_messages(p));
	dup2(saved, 1);
	close(saved);
	fseek(f, 0, SEEK_END);
	*stdout_bytes = ftell(f);
	fclose(f);
	return st;
}

/* Data PLplot cannot tick on its own: one point, equal values, a span of
 * 1e-300 at 1, values near the largest double, NaNs. */
static void test_awkward_ranges(void)
{
	pmm_plot *p = pmm_plot_new(2, 3);
	double one[1] = {1}, same[3] = {2, 2, 2}, tiny[3] = {1, 1 + 1e-15, 1 - 1e-15}, huge[2] = {-1e300, 1e300},
	       nan3[3] = {NAN, 1, NAN}, idx[3] = {0, 1, 2};
	const double *ys[5] = {one, same, tiny, huge, nan3};
	const size_t ns[5] = {1, 3, 3, 2, 3};
	for (int k = 0; k < 5; k++) {
		pmm_plot_axes a;
		pmm_plot_axes_default(&a);
		a.xlabel = "i [-]";
		a.ylabel = "value [-]";
		a.zero_line = k % 2;
		a.equal = k == 3;
		CHECK(pmm_plot_set_axes(p, k, &a) == PMM_OK, "axes %d", k);
		CHECK(pmm_plot_add_series(p, k, "# data & <more>", idx, ys[k], ns[k], PMM_PLOT_LINE_MARKERS, k) ==
			      PMM_OK, "series %d", k);
	}
	char path[512];
	long out;
	tmp_path(path, sizeof path, "awkward.svg");
	CHECK(write_quietly(p, path, &out) == PMM_OK, "awkward ranges drawn");
	CHECK(out == 0, "%ld bytes on stdout", out);
	CHECK(count_in_file(path, "class=\"pmm-series\"") == 5, "5 series groups");
	CHECK(count_in_file(path, "</svg>") == 1, "complete SVG");
	/* one title in each series group and one in its legend entry */
	CHECK(count_in_file(path, "<title># data &amp; &lt;more&gt;</title>") == 10, "labels escaped");
	pmm_plot_free(p);
}

/* ---- fit plots against the first-harmonic formulas ---- */

static const double Yv = -0.02, Yvvv = 0.05, Yvd = -0.017, Yr = 0.008, Yrd = -0.0009, omega = 5.24;

static pmm_model *reference_model(void)
{
	pmm_model *m = pmm_model_new();
	size_t c;
	pmm_model_add_condition(m, 1.5, 0.0655, PMM_REGIME_AHEAD, &c);
	pmm_model_set_mass(m, c, PMM_MASS_M, 0.018, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_IZ, 0.0011, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_mass(m, c, PMM_MASS_XG, 0, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set(m, c, PMM_EQ_Y, "v", Yv, PMM_SOURCE_GIVEN);
	pmm_model_set(m, c, PMM_EQ_Y, "vvv", Yvvv, PMM_SOURCE_GIVEN);
	pmm_model_set(m, c, PMM_EQ_Y, "v.", Yvd, PMM_SOURCE_GIVEN);
	pmm_model_set(m, c, PMM_EQ_Y, "r", Yr, PMM_SOURCE_GIVEN);
	pmm_model_set(m, c, PMM_EQ_Y, "r.", Yrd, PMM_SOURCE_GIVEN);
	return m;
}

static void write_harmonics(const char *path)
{
	FILE *f = fopen(path, "w");
	fprintf(f, "# a hand-made pmm harmonics table\n"
		   "run,mode,h_T,Fn,omega' [-],beta [deg],delta [deg],eta,v'a,v.'a,r'a,r.'a,u'a,u.'a,"
		   "X'0,X'in,X'out,Y'0,Y'in,Y'out,N'0,N'in,N'out,inertia,flags\n");
	for (int k = 1; k <= 3; k++) {
		double va = 0.08 * k, ra = 0.2 * k, b = 6.0 * k * DEG;
		fprintf(f, "C%d,C,1.5,0.0655,%.17g,0,0,1,%.17g,%.17g,0,0,0,0,0,0,0,0,%.17g,%.17g,0,0,0,removed,ok\n", k,
			omega, va, omega * va, -Yvd * omega * va, Yv * va + 0.75 * Yvvv * va * va * va);
		fprintf(f, "D%d,D,1.5,0.0655,%.17g,0,0,1,0,0,%.17g,%.17g,0,0,0,0,0,0,%.17g,%.17g,0,0,0,removed,ok\n", k,
			omega, ra, omega * ra, -Yrd * omega * ra, -Yr * ra);
		fprintf(f, "A%d,A,1.5,0.0655,nan,%.17g,0,1,0,0,0,0,0,0,0,0,0,%.17g,0,0,0,0,0,none,ok\n", k, b / DEG,
			-Yv * sin(b) - Yvvv * pow(sin(b), 3));
	}
	fprintf(f, "C9,C,1.5,0.0655,5.24,0,0,1,0.3,1.5,0,0,0,0,0,0,0,0,1,1,0,0,0,removed,snr\n");
	fclose(f);
}

static double largest_residual(const pmm_plot *p, int panel)
{
	double r = 0;
	const struct pmm_plot_panel *pn = &p->panel[panel];
	for (size_t i = 0; i < pn->ns; i++)
		for (size_t k = 0; k < pn->s[i].n; k++)
			r = fmax(r, fabs(pn->s[i].y[k]));
	return pn->ns ? r : INFINITY;
}

static void test_fit_formulas(void)
{
	char csv[512], svg[512];
	tmp_path(csv, sizeof csv, "harmonics.csv");
	write_harmonics(csv);
	pmm_model *m = reference_model();
	static const int kinds[3] = {PMM_PLOT_FIT_SWAY, PMM_PLOT_FIT_YAW, PMM_PLOT_FIT_DRIFT};
	for (int i = 0; i < 3; i++) {
		pmm_plot_fit_opts o;
		pmm_plot_fit_opts_default(&o, kinds[i]);
		o.equations = 1u << PMM_EQ_Y;
		pmm_plot *p = NULL;
		pmm_plot_fit_info info;
		pmm_error err = {0};
		int st = pmm_plot_fit(csv, m, &o, &p, &info, &err);
		CHECK(st == PMM_OK, "%s: %s", pmm_plot_fit_kind_name(kinds[i]), err.text);
		if (st != PMM_OK)
			continue;
		CHECK(info.runs_used == 3 && info.series_groups == 1 && info.no_model == 0, "%s: runs %zu",
		      pmm_plot_fit_kind_name(kinds[i]), info.runs_used);
		CHECK(info.runs_flagged == (kinds[i] == PMM_PLOT_FIT_SWAY), "flagged %zu", info.runs_flagged);
		/* panels: value out, value in, residual out, residual in (steady: value, residual) */
		int nres = kinds[i] == PMM_PLOT_FIT_DRIFT ? 1 : 2, first = kinds[i] == PMM_PLOT_FIT_DRIFT ? 1 : 2;
		for (int q = 0; q < nres; q++) {
			double r = largest_residual(p, first + q);
			CHECK(r < 1e-12, "%s panel %d: residual %.3g", pmm_plot_fit_kind_name(kinds[i]), first + q, r);
			CHECK(pmm_plot_series_count(p, q) == 2, "curve and points");
		}
		tmp_path(svg, sizeof svg, "fit.svg");
		long out;
		CHECK(write_quietly(p, svg, &out) == PMM_OK && out == 0, "fit figure written quietly");
		pmm_plot_free(p);
	}
	/* the describing function of v'^3 at v'a 0.24: 3/4 v'a^3 (sway out-of-phase curve) */
	pmm_plot_fit_opts o;
	pmm_plot_fit_opts_default(&o, PMM_PLOT_FIT_SWAY);
	o.equations = 1u << PMM_EQ_Y;
	pmm_plot *p;
	if (pmm_plot_fit(csv, m, &o, &p, NULL, NULL) == PMM_OK) {
		const struct pmm_plot_series *c = &p->panel[0].s[0];
		const double va = c->x[c->n - 1];
		CHECK_NEAR(va, 0.24, 1e-15);
		CHECK_REL(c->y[c->n - 1], Yv * va + 0.75 * Yvvv * va * va * va, 1e-12);
		pmm_plot_free(p);
	}
	pmm_model_free(m);
}

static void test_bad_tables(void)
{
	char path[512];
	tmp_path(path, sizeof path, "bad.csv");
	test_write_text(path, "# comment\nrun,mode,h_T,Fn,omega' [-],beta [deg],delta [deg],eta,X'0,Y'0,N'0,flags\n"
			      "A1,A,1.5,0.0655,nan,4,0,1,0,0.001,0,ok\nA2,A,1.5,0.0655,nan,x8,0,1,0,0.002,0,ok\n");
	pmm_plot_fit_opts o;
	pmm_plot_fit_opts_default(&o, PMM_PLOT_FIT_DRIFT);
	pmm_plot *p = NULL;
	pmm_error err = {0};
	CHECK(pmm_plot_fit(path, NULL, &o, &p, NULL, &err) == PMM_EPARSE && err.line == 4 && err.column == 6,
	      "bad number at 4:6, got %ld:%ld %s", err.line, err.column, err.text);
	CHECK(p == NULL, "no figure");
	test_write_text(path, "run,mode,h_T,Fn,omega' [-],beta [deg],delta [deg],eta,X'0,Y'0,N'0,flags\n"
			      "A1,A,1.5,0.0655,nan,4,0,1,0,0.001,0,ok\n");
	o.kind = PMM_PLOT_FIT_YAW;
	CHECK(pmm_plot_fit(path, NULL, &o, &p, NULL, &err) == PMM_EPARSE && strstr(err.text, "r'a") &&
		      err.line == 1,
	      "missing column: %s", err.text);
	tmp_path(path, sizeof path, "absent.csv");
	CHECK(pmm_plot_fit(path, NULL, &o, &p, NULL, &err) == PMM_EIO, "missing file");
	o.samples = 1;
	CHECK(pmm_plot_fit(path, NULL, &o, &p, NULL, &err) == PMM_EINVAL, "bad options");
}

int main(void)
{
	static check_step *const steps[] = {test_api_failures, test_awkward_ranges, test_fit_formulas,
					    test_bad_tables};
	return test_tmpdir_main(tmpdir, sizeof tmpdir, "plot", CHECK_STEPS(steps));
}
