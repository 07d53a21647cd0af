/* The figure: a retained description of panels, axes and series that costs
 * nothing in PLplot until it is written. Building it validates and copies
 * every input, so that pmm_plot_write hands PLplot only what it accepts
 * (PLplot exits the process on some bad arguments); the drawing itself is
 * plot_render.c. Also: output formats by file extension and the PLplot
 * device chosen for each among those installed. */
#include "grow.h"
#include "plot_private.h"

#include <math.h>
#include <plplot.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static char *dup_or_null(const char *s)
{
	return s && *s ? strdup(s) : NULL;
}

pmm_plot *pmm_plot_new(int rows, int cols)
{
	if (rows < 1 || rows > 8 || cols < 1 || cols > 8 || rows * cols > PMM_PLOT_MAX_PANELS)
		return NULL;
	pmm_plot *p = calloc(1, sizeof *p);
	if (!p)
		return NULL;
	p->panel = calloc((size_t)(rows * cols), sizeof *p->panel);
	if (!p->panel) {
		free(p);
		return NULL;
	}
	p->rows = rows;
	p->cols = cols;
	p->width = PMM_PLOT_DEFAULT_WIDTH;
	p->height = PMM_PLOT_DEFAULT_HEIGHT;
	for (int i = 0; i < 8; i++)
		p->row_weight[i] = 1.0;
	for (int i = 0; i < rows * cols; i++)
		for (int k = 0; k < 4; k++)
			p->panel[i].range[k] = NAN;
	return p;
}

static void free_panel(struct pmm_plot_panel *pn)
{
	for (size_t i = 0; i < pn->ns; i++) {
		free(pn->s[i].label);
		free(pn->s[i].x);
		free(pn->s[i].y);
	}
	free(pn->s);
	free(pn->xlabel);
	free(pn->ylabel);
	free(pn->title);
}

void pmm_plot_free(pmm_plot *p)
{
	if (!p)
		return;
	for (int i = 0; i < p->rows * p->cols; i++)
		free_panel(&p->panel[i]);
	free(p->panel);
	free(p->title);
	free(p);
}

int pmm_plot_set_title(pmm_plot *p, const char *title)
{
	if (!p)
		return PMM_EINVAL;
	char *t = dup_or_null(title);
	if (title && *title && !t)
		return PMM_ENOMEM;
	free(p->title);
	p->title = t;
	return PMM_OK;
}

int pmm_plot_set_size(pmm_plot *p, int width, int height)
{
	if (!p || width < 64 || width > 8000 || height < 64 || height > 8000)
		return PMM_EINVAL;
	p->width = width;
	p->height = height;
	return PMM_OK;
}

int pmm_plot_set_row_weight(pmm_plot *p, int row, double weight)
{
	if (!p || row < 0 || row >= p->rows || !(weight > 0) || !isfinite(weight))
		return PMM_EINVAL;
	p->row_weight[row] = weight;
	return PMM_OK;
}

void pmm_plot_axes_default(pmm_plot_axes *a)
{
	memset(a, 0, sizeof *a);
	a->xmin = a->xmax = a->ymin = a->ymax = NAN;
	a->legend = PMM_PLOT_LEGEND_AUTO;
}

static int range_ok(double lo, double hi)
{
	if (isnan(lo) || isnan(hi))
		return (isnan(lo) || isfinite(lo)) && (isnan(hi) || isfinite(hi));
	return isfinite(lo) && isfinite(hi) && hi > lo;
}

int pmm_plot_set_axes(pmm_plot *p, int panel, const pmm_plot_axes *a)
{
	if (!p || !a || panel < 0 || panel >= p->rows * p->cols || !a->xlabel || !*a->xlabel ||
	    !a->ylabel || !*a->ylabel || !range_ok(a->xmin, a->xmax) || !range_ok(a->ymin, a->ymax) ||
	    a->legend < PMM_PLOT_LEGEND_NONE || a->legend > PMM_PLOT_LEGEND_BOTTOM_RIGHT)
		return PMM_EINVAL;
	struct pmm_plot_panel *pn = &p->panel[panel];
	char *xl = strdup(a->xlabel), *yl = strdup(a->ylabel), *ti = dup_or_null(a->title);
	if (!xl || !yl || (a->title && *a->title && !ti)) {
		free(xl);
		free(yl);
		free(ti);
		return PMM_ENOMEM;
	}
	free(pn->xlabel);
	free(pn->ylabel);
	free(pn->title);
	pn->xlabel = xl;
	pn->ylabel = yl;
	pn->title = ti;
	pn->range[0] = a->xmin;
	pn->range[1] = a->xmax;
	pn->range[2] = a->ymin;
	pn->range[3] = a->ymax;
	pn->equal = a->equal != 0;
	pn->zero_line = a->zero_line != 0;
	pn->legend = a->legend;
	pn->has_axes = 1;
	return PMM_OK;
}

static double *copy_values(const double *v, size_t n)
{
	double *c = malloc((n ? n : 1) * sizeof *c);
	if (c && n)
		memcpy(c, v, n * sizeof *c);
	return c;
}

int pmm_plot_add_series(pmm_plot *p, int panel, const char *label, const double *x,
			const double *y, size_t n, int draw, int style)
{
	int kind = draw & (PMM_PLOT_LINE | PMM_PLOT_MARKERS);
	if (!p || panel < 0 || panel >= p->rows * p->cols || (n && (!x || !y)) || !kind ||
	    (draw & ~(PMM_PLOT_LINE_MARKERS | PMM_PLOT_THIN)) || style < 0)
		return PMM_EINVAL;
	struct pmm_plot_panel *pn = &p->panel[panel];
	struct pmm_plot_series *grown = pmm_grow(pn->s, pn->ns, &pn->cap, sizeof *grown, 8);
	if (!grown)
		return PMM_ENOMEM;
	pn->s = grown;
	struct pmm_plot_series s = {dup_or_null(label), draw, style % PMM_PLOT_STYLES, n,
				    copy_values(x, n), copy_values(y, n)};
	if (!s.x || !s.y || (label && *label && !s.label)) {
		free(s.label);
		free(s.x);
		free(s.y);
		return PMM_ENOMEM;
	}
	pn->s[pn->ns++] = s;
	return PMM_OK;
}

size_t pmm_plot_series_count(const pmm_plot *p, int panel)
{
	if (!p || panel < 0 || panel >= p->rows * p->cols)
		return 0;
	return p->panel[panel].ns;
}

const char *pmm_plot_messages(const pmm_plot *p)
{
	return p ? p->messages : "";
}

/* ---- formats and devices ---- */

int pmm_plot_format_of_path(const char *path)
{
	static const char *const ext[PMM_PLOT_FORMAT_COUNT] = {".svg", ".pdf", ".png"};
	size_t n = path ? strlen(path) : 0;
	for (int f = 0; f < PMM_PLOT_FORMAT_COUNT; f++)
		if (n > 4 && !strcasecmp(path + n - 4, ext[f]))
			return f;
	return -1;
}

/* Devices in order of preference: cairo renders best, Qt next; libharu's
 * pdf driver has only the Type 1 base fonts. */
static const char *const device_order[PMM_PLOT_FORMAT_COUNT][4] = {
	{"svg", NULL},
	{"pdfcairo", "pdfqt", "pdf", NULL},
	{"pngcairo", "pngqt", NULL},
};

static int installed(const char *const *names, int n, const char *want)
{
	for (int i = 0; i < n; i++)
		if (names[i] && !strcmp(names[i], want))
			return 1;
	return 0;
}

const char *pmm_plot_device(int format)
{
	if (format < 0 || format >= PMM_PLOT_FORMAT_COUNT)
		return NULL;
	enum { CAP = 128 };
	const char *menu[CAP], *name[CAP];
	const char **pm = menu, **pn = name;
	int n = CAP;
	plgDevs(&pm, &pn, &n);
	for (int k = 0; device_order[format][k]; k++)
		if (installed(name, n, device_order[format][k]))
			return device_order[format][k];
	return NULL;
}

/* Every panel with series must have axes (labels are what the figure says). */
static int check_panels(const pmm_plot *p, pmm_error *err)
{
	for (int i = 0; i < p->rows * p->cols; i++)
		if (p->panel[i].ns && !p->panel[i].has_axes)
			return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
					     "panel %d has series but no axes labels", i);
	return PMM_OK;
}

int pmm_plot_write(pmm_plot *p, const char *path, pmm_error *err)
{
	if (!p || !path || !*path)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "no figure or no output path");
	p->messages[0] = '\0';
	int fmt = pmm_plot_format_of_path(path);
	if (fmt < 0)
		return pmm_error_set(err, PMM_ENOTFOUND, path, 0, 0,
				     "unknown plot format: the file name must end in .svg, .pdf or .png");
	int st = check_panels(p, err);
	if (st != PMM_OK)
		return st;
	const char *dev = pmm_plot_device(fmt);
	if (!dev)
		return pmm_error_set(err, PMM_ENOTFOUND, path, 0, 0,
				     "no installed PLplot device writes %s (install plplot-driver-cairo "
				     "or plplot-driver-qt)", fmt == PMM_PLOT_PDF ? "PDF" : "PNG");
	return pmm_plot_render(p, dev, fmt, path, err);
}
