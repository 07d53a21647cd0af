/* The residual figure of a fit's rows (pmm fit --write-rows): residuals
 * against fitted values (a pattern there is a missing term), studentized
 * residuals against leverage (a point far right and far from zero moves the
 * fit: a large Cook's distance). One series per kind of row, so that the
 * steady means and the harmonic components of a mixed fit can be told apart. */
#include "plot_private.h"

#include <stdlib.h>
#include <string.h>

static const char *const kinds[] = {"steady", "mean", "cos", "sin", "time", "row"};
#define NKIND (sizeof kinds / sizeof kinds[0])

static int add_kind(pmm_plot *p, int panel, const pmm_plot_table *t, int ck, const double *x, const double *y,
		    size_t kind, double *xs, double *ys)
{
	size_t m = 0;
	for (size_t i = 0; i < t->nrow; i++)
		if (!strcmp(pmm_plot_table_text(t, i, ck), kinds[kind])) {
			xs[m] = x[i];
			ys[m++] = y[i];
		}
	return m ? pmm_plot_add_series(p, panel, kinds[kind], xs, ys, m, PMM_PLOT_MARKERS, (int)kind) : PMM_OK;
}

int pmm_plot_rows(const char *path, pmm_plot **out, pmm_error *err)
{
	pmm_plot_table *t = NULL;
	int st = pmm_plot_table_for_figure(path, out, &t, err);
	if (st != PMM_OK)
		return st;
	const double *fitted = NULL, *resid = NULL, *lev = NULL, *stud = NULL;
	const int ck = pmm_plot_table_find(t, "row_kind");
	if (ck < 0)
		st = pmm_error_set(err, PMM_ENOTFOUND, path, t->header_line, 0,
				   "not a `pmm fit --write-rows` file: no 'row_kind' column");
	else if (t->nrow == 0)
		st = pmm_error_set(err, PMM_EDATA, path, t->header_line, 0, "no rows: nothing to plot");
	const pmm_plot_column_ cols[] = {
		{"fitted", &fitted}, {"residual", &resid}, {"leverage", &lev}, {"studentized_residual", &stud}};
	if (st == PMM_OK)
		st = pmm_plot_table_columns(t, cols, sizeof cols / sizeof cols[0], err);
	pmm_plot *p = NULL;
	double *xs = NULL, *ys = NULL;
	if (st == PMM_OK && (!(p = pmm_plot_new(1, 2)) || !(xs = malloc(t->nrow * sizeof *xs)) ||
			     !(ys = malloc(t->nrow * sizeof *ys))))
		st = pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	static const char *const xl[2] = {"fitted value [-]", "leverage h_ii [-]"};
	static const char *const yl[2] = {"residual y - fitted [-]", "studentized residual [-]"};
	static const char *const ti[2] = {"residuals against fitted values", "studentized residuals against leverage"};
	for (int k = 0; k < 2 && st == PMM_OK; k++) {
		pmm_plot_axes a;
		pmm_plot_axes_default(&a);
		a.xlabel = xl[k];
		a.ylabel = yl[k];
		a.title = ti[k];
		a.zero_line = 1;
		st = pmm_plot_set_axes(p, k, &a);
		for (size_t kind = 0; kind < NKIND && st == PMM_OK; kind++)
			st = add_kind(p, k, t, ck, k ? lev : fitted, k ? stud : resid, kind, xs, ys);
	}
	free(xs);
	free(ys);
	return pmm_plot_table_figure_done(path, t, p, st, "Rows of the fit: residuals", out, err);
}
