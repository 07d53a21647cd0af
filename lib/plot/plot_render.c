/* Drawing a figure with PLplot, and keeping PLplot's habits away from the
 * user: PLplot prompts on stdout when it lacks a device or a file name,
 * prints warnings to stderr, and calls exit() on a fatal error. Here the
 * device and the file are always set (SVG gets a FILE opened by us through
 * plsfile, so that a bad path is our error, not PLplot's prompt loop), the
 * exit handler longjmps back into pmm_plot_render, plabort messages go to a
 * buffer (plsError), and stdout and stderr point at a temporary file while
 * PLplot runs, whose text becomes pmm_plot_messages. The handlers are
 * process-wide because PLplot's are; one figure is written at a time.
 *
 * The layout is a grid of cells in normalised device coordinates with
 * margins counted in character heights; the legend is drawn here (not with
 * pllegend) so that its samples use exactly the series' own line pattern and
 * marker. In SVG each series, label and legend entry is wrapped in a <g>
 * with a class, written into the same FILE between PLplot calls (PLplot's
 * svg driver writes each element whole, as it is drawn). */
#include "plot_private.h"

#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* cmap0 entries */
enum { COL_BG = 0, COL_AXES = 1, COL_GRID = 2, COL_SERIES = 3 };

static const unsigned char series_rgb[PMM_PLOT_STYLES][3] = {
	{0, 0, 0},       {0, 68, 170},  {170, 34, 0},  {0, 110, 50},
	{100, 50, 150},  {150, 95, 0},  {80, 80, 80},  {0, 120, 140},
};
/* PLplot symbol codes: open circle, square, triangle, diamond, cross, plus,
 * filled square, asterisk */
static const PLINT marker_code[PMM_PLOT_STYLES] = {4, 6, 7, 11, 5, 2, 16, 3};
/* PLplot's built-in line styles: 1 solid, 2..8 dash patterns */
static const PLINT line_code[PMM_PLOT_STYLES] = {1, 2, 3, 4, 5, 6, 7, 8};

/* ---- PLplot's exit and abort handlers ---- */

static jmp_buf *exit_jump;        /* the render in progress, NULL outside */
static char exit_text[512];

static int on_plexit(PLCHAR_VECTOR msg)
{
	snprintf(exit_text, sizeof exit_text, "%s", msg ? msg : "");
	if (exit_jump)
		longjmp(*exit_jump, 1);
	return 1;
}

static void on_plabort(PLCHAR_VECTOR msg)
{
	(void)msg; /* plsError's buffer receives the text */
}

/* ---- standard output and error redirected while PLplot runs ---- */

struct quiet {
	FILE *tmp;
	int saved[2];
};

static void quiet_begin(struct quiet *q)
{
	fflush(stdout);
	fflush(stderr);
	q->saved[0] = q->saved[1] = -1;
	q->tmp = tmpfile();
	if (!q->tmp)
		return;
	for (int fd = 1; fd <= 2; fd++) {
		q->saved[fd - 1] = dup(fd);
		if (q->saved[fd - 1] >= 0)
			dup2(fileno(q->tmp), fd);
	}
}

static void quiet_end(struct quiet *q, char *buf, size_t size)
{
	fflush(stdout);
	fflush(stderr);
	for (int fd = 1; fd <= 2; fd++)
		if (q->saved[fd - 1] >= 0) {
			dup2(q->saved[fd - 1], fd);
			close(q->saved[fd - 1]);
		}
	if (!q->tmp)
		return;
	size_t len = strlen(buf);
	rewind(q->tmp);
	if (len + 1 < size)
		len += fread(buf + len, 1, size - 1 - len, q->tmp);
	buf[len] = '\0';
	fclose(q->tmp);
}

static void append_message(char *buf, size_t size, const char *text)
{
	size_t len = strlen(buf);
	if (len + 1 < size)
		snprintf(buf + len, size - len, "%s%s", len && buf[len - 1] != '\n' ? "\n" : "", text);
}

/* ---- SVG grouping ---- */

struct frame {
	FILE *svg;              /* SVG output (shared with PLplot), else NULL */
	double char_x, char_y;  /* one character height in NDC, horizontally and vertically */
	double page_w, page_h;  /* mm */
	double scale;           /* character scale of the figure */
};

static void svg_escaped(FILE *f, const char *s)
{
	for (; *s; s++) {
		switch (*s) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		default: fputc(*s, f);
		}
	}
}

static void group_open(const struct frame *fr, const char *cls, const char *title)
{
	if (!fr->svg)
		return;
	fprintf(fr->svg, "<g class=\"%s\">", cls);
	if (title) {
		fputs("<title>", fr->svg);
		svg_escaped(fr->svg, title);
		fputs("</title>", fr->svg);
	}
	fputc('\n', fr->svg);
}

static void group_close(const struct frame *fr)
{
	if (fr->svg)
		fputs("</g>\n", fr->svg);
}

/* PLplot reads '#' as its escape character: a literal one is "##". */
static void pl_text(const char *in, char *out, size_t size)
{
	size_t k = 0;
	for (; *in && k + 3 < size; in++) {
		if (*in == '#')
			out[k++] = '#';
		out[k++] = *in;
	}
	out[k] = '\0';
}

/* The width of a label in mm, estimated from its characters (PLplot's own
 * string-length function is not in its public API): UTF-8 continuation
 * bytes do not count, and a sans-serif glyph is at most about 0.7 em wide. */
static double text_width(const char *s, double ht)
{
	size_t n = 0;
	for (; *s; s++)
		n += ((unsigned char)*s & 0xC0) != 0x80;
	return 0.7 * ht * (double)n;
}

/* A label beside the viewport; one longer than room (mm) is set smaller,
 * down to 0.6 of the figure's size, so that it stays beside its panel. */
static void mtex(const struct frame *fr, const char *cls, const char *side, double disp,
		 const char *text, double room)
{
	char buf[1024];
	if (!text || !*text)
		return; /* an empty string makes the svg driver print to stdout */
	PLFLT def, ht;
	plgchr(&def, &ht);
	double w = text_width(text, ht), k = w > room ? fmax(0.6, room / w) : 1.0;
	pl_text(text, buf, sizeof buf);
	group_open(fr, cls, NULL);
	if (k < 1)
		plschr(0, k * fr->scale);
	plmtex(side, disp / k, 0.5, 0.5, buf);
	if (k < 1)
		plschr(0, fr->scale);
	group_close(fr);
}

/* ---- ranges ---- */

static void data_range(const struct pmm_plot_panel *pn, int axis, double *lo, double *hi)
{
	*lo = INFINITY;
	*hi = -INFINITY;
	for (size_t i = 0; i < pn->ns; i++) {
		const struct pmm_plot_series *s = &pn->s[i];
		for (size_t k = 0; k < s->n; k++) {
			double v = axis ? s->y[k] : s->x[k], o = axis ? s->x[k] : s->y[k];
			if (isfinite(v) && isfinite(o)) {
				*lo = fmin(*lo, v);
				*hi = fmax(*hi, v);
			}
		}
	}
	if (pn->zero_line && axis) {
		*lo = fmin(*lo, 0.0);
		*hi = fmax(*hi, 0.0);
	}
}

/* A range PLplot can tick: finite, ordered, and not so narrow that pldtik
 * gives up (it exits the process on a tick spacing it cannot represent). */
static void sane_range(double *lo, double *hi, int pad)
{
	if (!isfinite(*lo) || !isfinite(*hi)) {
		*lo = 0.0;
		*hi = 1.0;
		return;
	}
	double mag = fmax(fabs(*lo), fabs(*hi)), span = *hi - *lo;
	if (span <= 1e-9 * mag || span < 1e-200) {
		double h = mag > 1e-200 ? 0.1 * mag : 1.0;
		*lo -= h;
		*hi += h;
		return;
	}
	if (pad) {
		*lo -= 0.05 * span;
		*hi += 0.05 * span;
	}
}

static void panel_window(const struct pmm_plot_panel *pn, double w[4])
{
	for (int axis = 0; axis < 2; axis++) {
		double lo, hi;
		data_range(pn, axis, &lo, &hi);
		const double flo = pn->range[2 * axis], fhi = pn->range[2 * axis + 1];
		int fixed_lo = !isnan(flo), fixed_hi = !isnan(fhi);
		if (fixed_lo)
			lo = flo;
		if (fixed_hi)
			hi = fhi;
		if (fixed_lo && fixed_hi)
			sane_range(&lo, &hi, 0);
		else
			sane_range(&lo, &hi, 1);
		w[2 * axis] = lo;
		w[2 * axis + 1] = hi;
	}
}

/* ---- series ---- */

static void set_pen(int style, int thin)
{
	plcol0(COL_SERIES + style);
	pllsty(thin ? 1 : line_code[style]);
	plwidth(thin ? 0.8 : 1.6);
}

static void draw_line(const struct pmm_plot_series *s)
{
	size_t k = 0;
	while (k < s->n) {
		while (k < s->n && !(isfinite(s->x[k]) && isfinite(s->y[k])))
			k++;
		size_t a = k;
		while (k < s->n && isfinite(s->x[k]) && isfinite(s->y[k]))
			k++;
		if (k - a >= 2)
			plline((PLINT)(k - a), s->x + a, s->y + a);
	}
}

static void draw_markers(const struct pmm_plot_series *s, const double w[4])
{
	pllsty(1);
	plwidth(1.0);
	for (size_t k = 0; k < s->n; k++) {
		PLFLT x = s->x[k], y = s->y[k];
		/* PLplot draws symbols outside the window too: keep them in */
		if (isfinite(x) && isfinite(y) && x >= w[0] && x <= w[1] && y >= w[2] && y <= w[3])
			plpoin(1, &x, &y, marker_code[s->style]);
	}
}

static void draw_series(const struct frame *fr, const struct pmm_plot_series *s, const double w[4])
{
	group_open(fr, "pmm-series", s->label ? s->label : "(unlabelled)");
	set_pen(s->style, s->draw & PMM_PLOT_THIN);
	if (s->draw & PMM_PLOT_LINE)
		draw_line(s);
	if (s->draw & PMM_PLOT_MARKERS)
		draw_markers(s, w);
	group_close(fr);
}

/* ---- legend ---- */

/* Legend entries are the distinct labels, in order of first appearance:
 * series sharing a label (a model curve and its test points) share an
 * entry that shows the line and the marker. */
struct entry {
	const char *label;
	int style, line, marker, thin;
};

static size_t legend_entries(const struct pmm_plot_panel *pn, struct entry *e, size_t cap)
{
	size_t n = 0;
	for (size_t i = 0; i < pn->ns; i++) {
		const struct pmm_plot_series *s = &pn->s[i];
		if (!s->label)
			continue;
		size_t k = 0;
		while (k < n && strcmp(e[k].label, s->label))
			k++;
		if (k == n) {
			if (n == cap)
				continue;
			e[n++] = (struct entry){s->label, s->style, 0, 0, 1};
		}
		e[k].line |= (s->draw & PMM_PLOT_LINE) != 0;
		e[k].marker |= (s->draw & PMM_PLOT_MARKERS) != 0;
		if (s->draw & PMM_PLOT_LINE)
			e[k].thin &= (s->draw & PMM_PLOT_THIN) != 0;
	}
	return n;
}

/* Points of the panel inside the rectangle r (fractions of the window),
 * and of a line series the points along its segments too (a line through
 * a corner covers it as much as markers in it do). */
static size_t points_in(const struct pmm_plot_panel *pn, const double w[4], const double r[4])
{
	enum { STEPS = 8 };
	size_t n = 0;
	for (size_t i = 0; i < pn->ns; i++) {
		const struct pmm_plot_series *s = &pn->s[i];
		for (size_t k = 0; k < s->n; k++) {
			const int seg = (s->draw & PMM_PLOT_LINE) && k + 1 < s->n && isfinite(s->x[k + 1]) &&
					isfinite(s->y[k + 1]);
			for (int j = 0; j < (seg ? STEPS : 1); j++) {
				const double a = (double)j / STEPS;
				const double x = seg ? s->x[k] + a * (s->x[k + 1] - s->x[k]) : s->x[k];
				const double y = seg ? s->y[k] + a * (s->y[k + 1] - s->y[k]) : s->y[k];
				double fx = (x - w[0]) / (w[1] - w[0]), fy = (y - w[2]) / (w[3] - w[2]);
				n += fx >= r[0] && fx <= r[1] && fy >= r[2] && fy <= r[3];
			}
		}
	}
	return n;
}

static size_t legend_box(const struct pmm_plot_panel *pn, const double w[4], double bw, double bh,
			 double box[4])
{
	const double m = 0.015;
	double cand[4][4] = {
		{1 - m - bw, 1 - m, 1 - m - bh, 1 - m}, /* top right */
		{m, m + bw, 1 - m - bh, 1 - m},         /* top left */
		{1 - m - bw, 1 - m, m, m + bh},         /* bottom right */
		{m, m + bw, m, m + bh},                 /* bottom left */
	};
	int pick = 0;
	size_t best = (size_t)-1;
	switch (pn->legend) {
	case PMM_PLOT_LEGEND_TOP_LEFT: pick = 1; break;
	case PMM_PLOT_LEGEND_BOTTOM_RIGHT: pick = 2; break;
	case PMM_PLOT_LEGEND_BOTTOM_LEFT: pick = 3; break;
	case PMM_PLOT_LEGEND_AUTO: {
		for (int c = 0; c < 4; c++) {
			size_t n = points_in(pn, w, cand[c]);
			if (n < best) {
				best = n;
				pick = c;
			}
		}
		break;
	}
	default: break;
	}
	memcpy(box, cand[pick], sizeof cand[pick]);
	return best;
}

static void draw_entry(const struct frame *fr, const struct entry *e, double x0, double x1,
		       double y, double pad)
{
	char buf[1024];
	group_open(fr, "pmm-legend-entry", e->label);
	PLFLT lx[2] = {x0, x1}, ly[2] = {y, y};
	set_pen(e->style, e->thin);
	if (e->line)
		plline(2, lx, ly);
	if (e->marker) {
		PLFLT mx = 0.5 * (x0 + x1), my = y;
		pllsty(1);
		plwidth(1.0);
		plpoin(1, &mx, &my, marker_code[e->style]);
	}
	plcol0(COL_AXES);
	pl_text(e->label, buf, sizeof buf);
	plptex(x1 + pad, y, 1.0, 0.0, 0.0, buf);
	group_close(fr);
}

/* The legend's size as fractions of the viewport (0 when there is none),
 * with the row height and the sample and padding widths. */
struct legend_size {
	size_t n;
	double bw, bh, row, sample, pad;
};

static struct legend_size legend_size(const struct pmm_plot_panel *pn, struct entry *e, double vp_w_mm,
				      double vp_h_mm, double scale)
{
	struct legend_size L = {0};
	L.n = pn->legend == PMM_PLOT_LEGEND_NONE ? 0 : legend_entries(pn, e, 64);
	if (!L.n)
		return L;
	plschr(0, 0.85 * scale);
	PLFLT def, ht;
	plgchr(&def, &ht);
	plschr(0, scale);
	double text_w = 0;
	for (size_t i = 0; i < L.n; i++)
		text_w = fmax(text_w, text_width(e[i].label, ht));
	L.row = 1.45 * ht / vp_h_mm;
	L.sample = 3.2 * ht / vp_w_mm;
	L.pad = 0.7 * ht / vp_w_mm;
	L.bw = fmin(0.95, 3 * L.pad + L.sample + text_w / vp_w_mm);
	L.bh = fmin(0.95, (L.n + 0.3) * L.row);
	return L;
}

/* The layout rule for legends: when every inside corner would cover data,
 * the window grows upwards until the band above the data holds the legend.
 * Returns 1 when it grew (an equal-scale panel then needs its viewport
 * again, which changes the legend's share of it: the caller repeats). */
static int make_room_for_legend(const struct pmm_plot_panel *pn, double w[4], double vp_w_mm, double vp_h_mm,
				double scale)
{
	struct entry e[64];
	const struct legend_size L = legend_size(pn, e, vp_w_mm, vp_h_mm, scale);
	if (!L.n || pn->legend != PMM_PLOT_LEGEND_AUTO || L.bh > 0.6)
		return 0;
	double box[4];
	if (legend_box(pn, w, L.bw, L.bh, box) == 0)
		return 0;
	const double band = L.bh + 0.03, span = w[3] - w[2];
	w[3] = w[2] + span / (1 - band);
	return 1;
}

static void draw_legend(const struct frame *fr, const struct pmm_plot_panel *pn, const double w[4],
			double vp_w_mm, double vp_h_mm, double scale)
{
	struct entry e[64];
	const struct legend_size L = legend_size(pn, e, vp_w_mm, vp_h_mm, scale);
	const size_t n = L.n;
	if (!n)
		return;
	plschr(0, 0.85 * scale);
	const double row = L.row, sample = L.sample, pad = L.pad, bw = L.bw, bh = L.bh;
	double box[4];
	legend_box(pn, w, bw, bh, box);
	plwind(0, 1, 0, 1);
	PLFLT bx[5] = {box[0], box[1], box[1], box[0], box[0]}, by[5] = {box[2], box[2], box[3], box[3], box[2]};
	group_open(fr, "pmm-legend", NULL);
	plcol0(COL_BG);
	plfill(4, bx, by);
	plcol0(COL_AXES);
	pllsty(1);
	plwidth(0.8);
	plline(5, bx, by);
	for (size_t i = 0; i < n; i++)
		draw_entry(fr, &e[i], box[0] + pad, box[0] + pad + sample, box[3] - (i + 0.65) * row, pad);
	group_close(fr);
	plwind(w[0], w[1], w[2], w[3]);
	plschr(0, scale);
}

/* ---- panels and the page ---- */

/* The layout rule for ticks: the smallest interval of 1, 2 or 5 times a
 * power of ten whose labels, as wide as they will be written, fit the axis
 * with a gap of a character between them (width: x axis; height: y axis,
 * labels written horizontally). PLplot's own choice ignores the label
 * widths, so that a narrow panel ran "0.000.050.10" together. */
static double tick_interval(double lo, double hi, double room_mm, double ht_mm, int vertical)
{
	const double span = hi - lo;
	if (!(span > 0) || !(room_mm > 0))
		return 0;  /* PLplot's own */
	static const double nice[3] = {1, 2, 5};
	const double base = pow(10, floor(log10(span / 20)));
	for (int k = 0; k < 40; k++) {
		const double d = nice[k % 3] * base * pow(10, k / 3);
		const long first = (long)ceil(lo / d - 1e-9), last = (long)floor(hi / d + 1e-9);
		const long n = last - first + 1;
		if (n < 2)
			return d;
		double need;
		if (vertical) {
			need = ht_mm * (2.0 * (double)n);
		} else {
			const int decimals = d >= 1 ? 0 : (int)ceil(-log10(d) - 1e-9);
			size_t chars = 0;
			for (long i = first; i <= last; i++) {
				char b[64];
				const double v = (double)i * d;
				snprintf(b, sizeof b, "%.*f", decimals, fabs(v) < 0.5 * d ? 0.0 : v);
				chars = strlen(b) > chars ? strlen(b) : chars;
			}
			need = (double)n * (0.75 * ht_mm * (double)chars + 1.2 * ht_mm);
		}
		if (need <= room_mm)
			return d;
	}
	return 0;
}

static void draw_axes(const struct frame *fr, const struct pmm_plot_panel *pn, const double w[4])
{
	plwind(w[0], w[1], w[2], w[3]);
	plcol0(COL_GRID);
	pllsty(1);
	plwidth(0.5);
	plbox("g", 0, 0, "g", 0, 0);
	if (pn->zero_line && w[2] < 0 && w[3] > 0) {
		PLFLT zx[2] = {w[0], w[1]}, zy[2] = {0, 0};
		plcol0(COL_AXES);
		plwidth(0.7);
		plline(2, zx, zy);
	}
	plcol0(COL_AXES);
	plwidth(1.0);
	PLFLT vx0, vx1, vy0, vy1, def, ht;
	plgvpd(&vx0, &vx1, &vy0, &vy1);
	plgchr(&def, &ht);
	const double w_mm = (vx1 - vx0) * fr->page_w, h_mm = (vy1 - vy0) * fr->page_h;
	plbox("bcnst", tick_interval(w[0], w[1], w_mm, ht, 0), 0, "bcnstv", tick_interval(w[2], w[3], h_mm, ht, 1), 0);
	mtex(fr, "pmm-xlabel", "b", 2.8, pn->xlabel, w_mm);
	mtex(fr, "pmm-ylabel", "l", 5.6, pn->ylabel, 0.9 * h_mm);
	mtex(fr, "pmm-title", "t", 0.8, pn->title, w_mm);
}

/* The viewport of panel cell [x0,x1] x [y0,y1] (NDC), margins in characters. */
static void set_viewport(const struct frame *fr, const struct pmm_plot_panel *pn, const double w[4],
			 double x0, double x1, double y0, double y1)
{
	double l = x0 + 7.6 * fr->char_x, r = x1 - 1.5 * fr->char_x;
	double b = y0 + 4.2 * fr->char_y, t = y1 - 2.4 * fr->char_y;
	if (r <= l + 0.02)
		r = l + 0.02;
	if (t <= b + 0.02)
		t = b + 0.02;
	double aspect = (w[3] - w[2]) / (w[1] - w[0]);
	if (pn->equal && aspect > 1e-3 && aspect < 1e3) {
		/* same mm per unit on both axes (beyond 1:1000 a plot would be a line) */
		plvpas(l, r, b, t, aspect);
	} else {
		plvpor(l, r, b, t);
	}
}

static void draw_panel(const struct frame *fr, const struct pmm_plot_panel *pn, double x0, double x1,
		       double y0, double y1)
{
	if (!pn->has_axes)
		return;
	double w[4];
	panel_window(pn, w);
	group_open(fr, "pmm-panel", pn->title);
	set_viewport(fr, pn, w, x0, x1, y0, y1);
	for (int pass = 0; pass < 4; pass++) {
		PLFLT ax0, ax1, ay0, ay1;
		plgvpd(&ax0, &ax1, &ay0, &ay1);
		if (!make_room_for_legend(pn, w, (ax1 - ax0) * fr->page_w, (ay1 - ay0) * fr->page_h, fr->scale) ||
		    !pn->equal)
			break;
		set_viewport(fr, pn, w, x0, x1, y0, y1);
	}
	draw_axes(fr, pn, w);
	for (size_t i = 0; i < pn->ns; i++)
		draw_series(fr, &pn->s[i], w);
	PLFLT vx0, vx1, vy0, vy1;
	plgvpd(&vx0, &vx1, &vy0, &vy1);
	draw_legend(fr, pn, w, (vx1 - vx0) * fr->page_w, (vy1 - vy0) * fr->page_h, fr->scale);
	group_close(fr);
}

static double char_scale(const pmm_plot *p)
{
	int n = p->rows > p->cols ? p->rows : p->cols;
	return n <= 1 ? 1.0 : n == 2 ? 0.9 : n <= 4 ? 0.8 : 0.7;
}

static void draw_figure(const pmm_plot *p, struct frame *fr)
{
	pladv(0);
	fr->scale = char_scale(p);
	plschr(0, fr->scale);
	plssym(0, 0.6 * fr->scale);
	PLFLT def, ht, xmin, xmax, ymin, ymax;
	plgchr(&def, &ht);
	plgspa(&xmin, &xmax, &ymin, &ymax);
	fr->page_w = xmax - xmin;
	fr->page_h = ymax - ymin;
	fr->char_x = ht / fr->page_w;
	fr->char_y = ht / fr->page_h;
	double top = 1.0;
	if (p->title) {
		char buf[1024];
		pl_text(p->title, buf, sizeof buf);
		top = 1.0 - 3.0 * fr->char_y;
		plvpor(0, 1, top, 1);
		plwind(0, 1, 0, 1);
		plcol0(COL_AXES);
		group_open(fr, "pmm-figure-title", NULL);
		plschr(0, 1.15 * char_scale(p));
		plptex(0.5, 0.6, 1.0, 0.0, 0.5, buf);
		plschr(0, char_scale(p));
		group_close(fr);
	}
	double wsum = 0;
	for (int r = 0; r < p->rows; r++)
		wsum += p->row_weight[r];
	double y1 = top;
	for (int r = 0; r < p->rows; r++) {
		double y0 = y1 - top * p->row_weight[r] / wsum;
		for (int c = 0; c < p->cols; c++)
			draw_panel(fr, &p->panel[r * p->cols + c], (double)c / p->cols,
				   (double)(c + 1) / p->cols, y0, y1);
		y1 = y0;
	}
}

static void set_colours(void)
{
	plscmap0n(COL_SERIES + PMM_PLOT_STYLES);
	plscol0(COL_BG, 255, 255, 255);
	plscol0(COL_AXES, 0, 0, 0);
	plscol0(COL_GRID, 215, 215, 215);
	for (int i = 0; i < PMM_PLOT_STYLES; i++)
		plscol0(COL_SERIES + i, series_rgb[i][0], series_rgb[i][1], series_rgb[i][2]);
}

/* ---- the session ---- */

/* Qt's drivers need a display unless told to draw off-screen. */
static void prepare_device(const char *dev)
{
	size_t n = strlen(dev);
	if (n > 2 && !strcmp(dev + n - 2, "qt") && !getenv("QT_QPA_PLATFORM") && !getenv("DISPLAY") &&
	    !getenv("WAYLAND_DISPLAY"))
		setenv("QT_QPA_PLATFORM", "offscreen", 0);
}

struct session {
	const pmm_plot *p;
	const char *dev;
	const char *path;
	FILE *svg;
	PLINT errcode;
	char errmsg[1024];
};

/* Everything between plinit and plend1. Returns 0, or -1 if the SVG stream
 * failed to flush. */
static int session_draw(struct session *s)
{
	struct frame fr = {s->svg, 0, 0, 0, 0, 1};
	draw_figure(s->p, &fr);
	pleop();
	if (s->svg && (fflush(s->svg) != 0 || ferror(s->svg)))
		return -1;
	return 0;
}

static void session_start(struct session *s)
{
	PLINT strm;
	plmkstrm(&strm);
	plsdev(s->dev);
	if (s->svg)
		plsfile(s->svg);
	else
		plsfnam(s->path);
	plspage(0, 0, s->p->width, s->p->height, 0, 0);
	plsError(&s->errcode, s->errmsg);
	set_colours();
	plinit();
	set_colours();
}

static long file_size(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static int open_output(const char *path, int fmt, FILE **svg, pmm_error *err)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot write the plot: %s", strerror(errno));
	if (fmt == PMM_PLOT_SVG)
		*svg = f;
	else
		fclose(f); /* the device opens it by name */
	return PMM_OK;
}

int pmm_plot_render(pmm_plot *p, const char *dev, int fmt, const char *path, pmm_error *err)
{
	struct session s = {p, dev, path, NULL, 0, ""};
	int st = open_output(path, fmt, &s.svg, err);
	if (st != PMM_OK)
		return st;
	prepare_device(dev);
	struct quiet q;
	quiet_begin(&q);
	jmp_buf env;
	volatile int flush_failed = 0, fatal = 0;
	exit_text[0] = '\0';
	exit_jump = &env;
	plsexit(on_plexit);
	plsabort(on_plabort);
	if (setjmp(env) == 0) {
		session_start(&s);
		flush_failed = session_draw(&s) != 0;
		plend1();
	} else {
		fatal = 1; /* the stream is abandoned: PLplot's state after plexit is unknown */
	}
	exit_jump = NULL;
	plsexit(NULL);
	plsabort(NULL);
	quiet_end(&q, p->messages, sizeof p->messages);
	if (s.errcode)
		append_message(p->messages, sizeof p->messages, s.errmsg);
	if (fatal)
		return pmm_error_set(err, PMM_EFAILED, path, 0, 0, "PLplot (device %s) failed: %s", dev,
				     exit_text);
	if (flush_failed)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "error writing the plot");
	if (s.errcode)
		return pmm_error_set(err, PMM_EFAILED, path, 0, 0, "PLplot (device %s): %s", dev, s.errmsg);
	if (file_size(path) <= 0)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "the PLplot device %s wrote nothing%s%s", dev,
				     p->messages[0] ? ": " : "", p->messages);
	return PMM_OK;
}
