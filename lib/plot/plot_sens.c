/* The sensitivity figure: how the manoeuvre measures of `pmm sensitivity`
 * move with what a PMM campaign does not measure. Three columns of panels,
 * the radius of gyration k/L (I'z), x'G and the rudder rate; two rows, the
 * tactical diameter and the 20/20 first overshoot; one series per depth. The
 * x'G column includes the baseline (the model's own x'G); the eta definition,
 * not a number, stays in the table. */
#include "plot_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const params[3] = {"radius of gyration k/L", "x'G", "rudder rate"};
static const char *const xlabels[3] = {"k/L [-] (I'z = m' (k/L)²)", "x'G [-]", "rudder rate [deg/s]"};
static const char *const measures[2] = {"tactical diameter [L]", "20/20 overshoot 1 [deg]"};
static const char *const ylabels[2] = {"tactical diameter [L]", "20/20 1st overshoot [deg]"};

/* The distinct depths of the table, in order of appearance. */
static size_t depths(const double *h, size_t n, double *out, size_t max)
{
	size_t k = 0;
	for (size_t i = 0; i < n; i++) {
		size_t j = 0;
		while (j < k && out[j] != h[i])
			j++;
		if (j == k && k < max)
			out[k++] = h[i];
	}
	return k;
}

static int add_panel_series(pmm_plot *p, pmm_plot_table *t, int col_param, int col_value, const double *h,
			    const double *xg, const double *y, double depth, int param, int panel, int style)
{
	double *xs = malloc(t->nrow * sizeof *xs), *ys = malloc(t->nrow * sizeof *ys);
	if (!xs || !ys) {
		free(xs);
		free(ys);
		return PMM_ENOMEM;
	}
	size_t m = 0;
	for (size_t i = 0; i < t->nrow; i++) {
		if (h[i] != depth)
			continue;
		const char *what = pmm_plot_table_text(t, i, col_param);
		double x;
		if (!strcmp(what, params[param])) {
			char *end;
			x = param == 1 ? xg[i] : strtod(pmm_plot_table_text(t, i, col_value), &end);
		} else if (param == 1 && !strcmp(what, "baseline")) {
			x = xg[i];
		} else {
			continue;
		}
		xs[m] = x;
		ys[m++] = y[i];
	}
	/* in order of x, so that the line reads left to right */
	for (size_t a = 1; a < m; a++)
		for (size_t b = a; b > 0 && xs[b] < xs[b - 1]; b--) {
			double tx = xs[b], ty = ys[b];
			xs[b] = xs[b - 1];
			ys[b] = ys[b - 1];
			xs[b - 1] = tx;
			ys[b - 1] = ty;
		}
	char label[64];
	snprintf(label, sizeof label, "h/T %g", depth);
	int st = m ? pmm_plot_add_series(p, panel, label, xs, ys, m, PMM_PLOT_LINE_MARKERS, style) : PMM_OK;
	free(xs);
	free(ys);
	return st;
}

int pmm_plot_sensitivity(const char *path, pmm_plot **out, pmm_error *err)
{
	pmm_plot_table *t = NULL;
	int st = pmm_plot_table_for_figure(path, out, &t, err);
	if (st != PMM_OK)
		return st;
	const double *h, *xg, *y[2];
	int cp = pmm_plot_table_find(t, "parameter"), cv = pmm_plot_table_find(t, "value");
	if (cp < 0 || cv < 0)
		st = pmm_error_set(err, PMM_ENOTFOUND, path, t->header_line, 0,
				   "not a `pmm sensitivity -f csv` table: no 'parameter' or 'value' column");
	const pmm_plot_column_ cols[] = {{"h/T", &h}, {"x'G", &xg}, {measures[0], &y[0]}, {measures[1], &y[1]}};
	if (st == PMM_OK)
		st = pmm_plot_table_columns(t, cols, sizeof cols / sizeof cols[0], err);
	pmm_plot *p = NULL;
	if (st == PMM_OK && !(p = pmm_plot_new(2, 3)))
		st = PMM_ENOMEM;
	double dep[PMM_PLOT_STYLES];
	size_t nd = st == PMM_OK ? depths(h, t->nrow, dep, PMM_PLOT_STYLES) : 0;
	for (int r = 0; r < 2 && st == PMM_OK; r++)
		for (int c = 0; c < 3 && st == PMM_OK; c++) {
			int panel = r * 3 + c;
			pmm_plot_axes a;
			pmm_plot_axes_default(&a);
			a.xlabel = xlabels[c];
			a.ylabel = ylabels[r];
			a.title = r == 0 ? params[c] : NULL;
			st = pmm_plot_set_axes(p, panel, &a);
			for (size_t d = 0; d < nd && st == PMM_OK; d++)
				st = add_panel_series(p, t, cp, cv, h, xg, y[r], dep[d], c, panel, (int)d);
		}
	return pmm_plot_table_figure_done(path, t, p, st, "Sensitivity of the manoeuvres to what was not measured",
					  out, err);
}
