/* The replay figure: a `pmm replay -o series` table drawn as the measured
 * and the predicted track (equal axes) beside the time histories of
 * heading, yaw rate, speed and rudder angle, measured as markers-and-line,
 * predicted as a line, so that where they part is plain to see. Channels the
 * record lacks (empty cells) are left out of their panel. */
#include "plot_private.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* panel, y label, measured column, predicted column */
static const struct {
	int panel;
	const char *ylabel, *meas, *pred;
} hist[] = {
	{ 1, "ψ [deg]", "measured psi [deg]", "predicted psi [deg]" },
	{ 2, "r [deg/s]", "measured r [deg/s]", "predicted r [deg/s]" },
	{ 3, "U [m/s]", "measured U [m/s]", "predicted U [m/s]" },
	{ 4, "β [deg]", "measured beta [deg]", "predicted beta [deg]" },
};

static int any_finite(const double *v, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (isfinite(v[i]))
			return 1;
	return 0;
}

static int pair(pmm_plot *p, int panel, const double *x, const double *ym, const double *yp, size_t n)
{
	int st = PMM_OK;
	if (ym && any_finite(ym, n))
		st = pmm_plot_add_series(p, panel, "measured", x, ym, n, PMM_PLOT_LINE_MARKERS, 0);
	if (st == PMM_OK)
		st = pmm_plot_add_series(p, panel, "predicted", x, yp, n, PMM_PLOT_LINE, 1);
	return st;
}

int pmm_plot_replay(const char *path, pmm_plot **out, pmm_error *err)
{
	pmm_plot_table *t = NULL;
	int st = pmm_plot_table_for_figure(path, out, &t, err);
	if (st != PMM_OK)
		return st;
	const double *tt = NULL, *mx = NULL, *my = NULL, *px = NULL, *py = NULL, *d = NULL;
	if (pmm_plot_table_find(t, "predicted x0 [m]") < 0)
		st = pmm_error_set(err, PMM_ENOTFOUND, path, t->header_line, 0,
				   "not a `pmm replay -o series` table: no 'predicted x0 [m]' column");
	const pmm_plot_column_ cols[] = {{"t [s]", &tt}, {"measured x0 [m]", &mx},
					 {"measured y0 [m]", &my}, {"predicted x0 [m]", &px},
					 {"predicted y0 [m]", &py}, {"delta [deg]", &d}};
	if (st == PMM_OK)
		st = pmm_plot_table_columns(t, cols, sizeof cols / sizeof cols[0], err);
	pmm_plot *p = NULL;
	if (st == PMM_OK && !(p = pmm_plot_new(3, 2)))
		st = PMM_ENOMEM;
	size_t n = t->nrow;
	if (st == PMM_OK) {
		pmm_plot_axes a;
		pmm_plot_axes_default(&a);
		a.xlabel = "y0 [m]";
		a.ylabel = "x0 [m]";
		a.title = "track";
		a.equal = 1;
		st = pmm_plot_set_axes(p, 0, &a);
		/* the track: each history against its own y0 */
		if (st == PMM_OK && any_finite(mx, n))
			st = pmm_plot_add_series(p, 0, "measured", my, mx, n, PMM_PLOT_LINE_MARKERS, 0);
		if (st == PMM_OK)
			st = pmm_plot_add_series(p, 0, "predicted", py, px, n, PMM_PLOT_LINE, 1);
	}
	for (size_t k = 0; st == PMM_OK && k < sizeof hist / sizeof hist[0]; k++) {
		const double *ym = NULL, *yp = NULL;
		st = pmm_plot_table_numbers(t, hist[k].pred, &yp, err);
		if (st == PMM_OK)
			st = pmm_plot_table_numbers(t, hist[k].meas, &ym, err);
		pmm_plot_axes a;
		pmm_plot_axes_default(&a);
		a.xlabel = "t [s]";
		a.ylabel = hist[k].ylabel;
		a.zero_line = k != 2;
		if (st == PMM_OK)
			st = pmm_plot_set_axes(p, hist[k].panel, &a);
		if (st == PMM_OK)
			st = pair(p, hist[k].panel, tt, ym, yp, n);
	}
	if (st == PMM_OK) {
		pmm_plot_axes a;
		pmm_plot_axes_default(&a);
		a.xlabel = "t [s]";
		a.ylabel = "δ [deg] (model's sign, as recorded)";
		a.zero_line = 1;
		st = pmm_plot_set_axes(p, 5, &a);
		if (st == PMM_OK)
			st = pmm_plot_add_series(p, 5, "rudder", tt, d, n, PMM_PLOT_LINE, 2);
	}
	return pmm_plot_table_figure_done(path, t, p, st, "Replay: measured and predicted", out, err);
}
