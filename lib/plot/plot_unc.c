/* The uncertainty figure: per condition a panel of stacked bars, one bar
 * per derivative (in the order of the uncertainty table), split into the
 * shares of the combined variance u^2 that each input common to all runs
 * and the precision carry (%). Bars are outlines drawn as closed lines, one
 * series per input, so that the legend names the inputs. */
#include <pmm/plot.h>
#include <pmm/uncertainty.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The rectangles of one input (or the precision, src = PMM_UNC_COUNT) over
 * the derivatives of condition k: 6 points each, NaN between them. */
static int add_input(pmm_plot *p, int panel, const pmm_unc_result *r, size_t k, int src, const char *label,
		     int style)
{
	size_t n = r->cond_n[k], m = 0;
	double *x = malloc((6 * n + 1) * sizeof *x), *y = malloc((6 * n + 1) * sizeof *y);
	if (!x || !y) {
		free(x);
		free(y);
		return PMM_ENOMEM;
	}
	int any = 0;
	for (size_t i = 0; i < n; i++) {
		const pmm_unc_coef *u = &r->coef[r->cond_first[k] + i];
		double u2 = u->u * u->u;
		if (!(u2 > 0))
			continue;
		/* the inputs independent per run are in the precision, not in u */
		double lo = 0;
		for (int s = 0; s < src && s < PMM_UNC_COUNT; s++)
			if (!r->spec.in[s].per_run)
				lo += u->contrib[s] * u->contrib[s];
		double v = src == PMM_UNC_COUNT ? u->precision * u->precision
			   : r->spec.in[src].per_run ? 0 : u->contrib[src] * u->contrib[src];
		if (!(v > 0))
			continue;
		any = 1;
		double a = 100 * lo / u2, b = 100 * (lo + v) / u2, xc = (double)(i + 1);
		const double px[6] = {xc - 0.35, xc - 0.35, xc + 0.35, xc + 0.35, xc - 0.35, NAN};
		const double py[6] = {a, b, b, a, a, NAN};
		for (int q = 0; q < 6; q++, m++) {
			x[m] = px[q];
			y[m] = py[q];
		}
	}
	int st = any ? pmm_plot_add_series(p, panel, label, x, y, m, PMM_PLOT_LINE, style) : PMM_OK;
	free(x);
	free(y);
	return st;
}

int pmm_uncertainty_plot(const pmm_unc_result *r, pmm_plot **out, pmm_error *err)
{
	if (!r || !out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	size_t npanel = 0;
	for (size_t k = 0; k < r->ncond; k++)
		npanel += r->cond_n[k] > 0;
	if (npanel == 0)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0, "no derivatives to plot");
	pmm_plot *p = pmm_plot_new((int)npanel, 1);
	if (!p)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	int st = pmm_plot_set_title(p, "Shares of the combined variance u² per derivative");
	int panel = 0;
	for (size_t k = 0; st == PMM_OK && k < r->ncond; k++) {
		if (!r->cond_n[k])
			continue;
		char title[160];
		const pmm_fit_condition *fc = &r->fit->cond[k];
		snprintf(title, sizeof title, "h/T %g, Fn %.4f%s: derivatives 1-%zu in the order of the table", fc->h_T,
			 fc->Fn, fc->regime == PMM_REGIME_ASTERN ? " astern" : "", r->cond_n[k]);
		pmm_plot_axes a;
		pmm_plot_axes_default(&a);
		a.xlabel = "derivative (row of the table)";
		a.ylabel = "share of u² [%]";
		a.title = title;
		a.ymin = 0;
		a.ymax = 100;
		a.xmin = 0;
		a.xmax = (double)r->cond_n[k] + 1;
		a.legend = PMM_PLOT_LEGEND_TOP_RIGHT;
		st = pmm_plot_set_axes(p, panel, &a);
		int style = 0;
		for (int s = 0; st == PMM_OK && s <= PMM_UNC_COUNT; s++)
			st = add_input(p, panel, r, k, s, s < PMM_UNC_COUNT ? pmm_unc_name(s) : "precision", style++);
		panel++;
	}
	if (st != PMM_OK) {
		pmm_plot_free(p);
		return pmm_error_set(err, st, NULL, 0, 0, "the uncertainty figure: %s", pmm_error_string(st));
	}
	*out = p;
	return PMM_OK;
}
