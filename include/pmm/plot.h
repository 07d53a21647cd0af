/* pmm/plot.h: figures for people, drawn with PLplot: the fit plots of the
 * paper's Figs. 3-12 (force and moment coefficients against drift and rudder
 * angle, harmonic components against the motion amplitudes, each with the
 * model's curve, the data points and their residuals) and the manoeuvre
 * plots of Figs. 13-19 (trajectories, time histories, spiral curves), from
 * the CSV files the other pmm commands write.
 *
 * Two levels. The figure (pmm_plot) is a thin retained layer over PLplot: a
 * grid of panels, each with labelled axes and a list of series (lines and/or
 * markers); nothing touches PLplot until pmm_plot_write, which draws the
 * whole figure in one go to SVG, PDF or PNG (chosen by the file extension,
 * among the PLplot devices installed). Series get a style number that picks
 * a line pattern, a marker and a colour together, so that curves stay
 * distinguishable in black and white. The builders (pmm_plot_fit,
 * pmm_plot_manoeuvre) read the CSV outputs of `pmm harmonics` and `pmm sim`
 * and return a figure for the caller to write.
 *
 * PLplot has one process-wide state and calls exit() on fatal errors.
 * pmm_plot_write therefore: validates everything before PLplot sees it;
 * traps PLplot's exit handler (plsexit) and abort messages (plsabort,
 * plsError) and turns them into a status; gives the SVG device an output
 * file it opened itself (plsfile), so that PLplot never prompts on stdout;
 * and, while PLplot runs, points the process's standard output and error at
 * a temporary file, so that nothing PLplot or its drivers (Qt, libharu)
 * print reaches the user. That text is kept: pmm_plot_messages. Because of
 * that, figures may be built in several threads but written from one thread
 * at a time, and no other thread should print while a figure is written.
 *
 * In SVG output every series is wrapped in <g class="pmm-series"> with a
 * <title> holding its label, and axis labels, panel titles and legend
 * entries in <g class="pmm-xlabel">, "pmm-ylabel", "pmm-title",
 * "pmm-legend-entry": the drawing is PLplot's, the grouping lets programs
 * (and the tests) find what is in a figure.
 *
 * Ownership: a pmm_plot is owned by the caller (pmm_plot_free); every string
 * and array passed in is copied. */
#ifndef PMM_PLOT_H
#define PMM_PLOT_H

#include <pmm/error.h>
#include <pmm/model.h>
#include <stddef.h>

/* ---- output formats and devices ---- */

enum pmm_plot_format { PMM_PLOT_SVG = 0, PMM_PLOT_PDF = 1, PMM_PLOT_PNG = 2, PMM_PLOT_FORMAT_COUNT = 3 };

/* The format of a file name by its extension (.svg, .pdf, .png, any case),
 * or -1. */
int pmm_plot_format_of_path(const char *path);

/* The PLplot device that writes format, among those installed, or NULL
 * when none is: SVG always "svg"; PDF "pdfcairo", "pdfqt" or "pdf"
 * (libharu); PNG "pngcairo" or "pngqt". */
const char *pmm_plot_device(int format);

/* ---- the figure ---- */

#define PMM_PLOT_DEFAULT_WIDTH 1000  /* points (SVG, PDF) or pixels (PNG) */
#define PMM_PLOT_DEFAULT_HEIGHT 750
#define PMM_PLOT_MAX_PANELS 64
#define PMM_PLOT_STYLES 8            /* distinct line/marker/colour styles */

typedef struct pmm_plot pmm_plot;

/* A new figure of rows x cols panels (1..8 each, at most PMM_PLOT_MAX_PANELS),
 * numbered row by row from 0 at the top left. NULL if out of memory or the
 * shape is bad. */
pmm_plot *pmm_plot_new(int rows, int cols);
void pmm_plot_free(pmm_plot *p);

/* The figure's title (NULL or "" for none); its size (64..8000 each). */
int pmm_plot_set_title(pmm_plot *p, const char *title);
int pmm_plot_set_size(pmm_plot *p, int width, int height);

/* The relative height of a row (> 0, default 1): a residual row under a
 * value row is typically 0.5. */
int pmm_plot_set_row_weight(pmm_plot *p, int row, double weight);

/* Where a panel's legend goes. AUTO picks the inside corner that covers the
 * fewest data points. */
enum pmm_plot_legend {
	PMM_PLOT_LEGEND_NONE = 0,
	PMM_PLOT_LEGEND_AUTO,
	PMM_PLOT_LEGEND_TOP_LEFT,
	PMM_PLOT_LEGEND_TOP_RIGHT,
	PMM_PLOT_LEGEND_BOTTOM_LEFT,
	PMM_PLOT_LEGEND_BOTTOM_RIGHT
};

/* The axes of a panel: labels with their units as people read them (UTF-8,
 * the paper's symbols: "β [deg]", "Y' [-]"); ranges NaN = from the data
 * (with a margin); equal = 1 for the same scale on both axes (tracks);
 * zero_line = 1 to draw the line y = 0. */
typedef struct pmm_plot_axes {
	const char *xlabel, *ylabel, *title;
	double xmin, xmax, ymin, ymax;
	int equal;
	int zero_line;
	int legend;  /* enum pmm_plot_legend */
} pmm_plot_axes;

/* Axes with no labels, automatic ranges, no zero line, AUTO legend. */
void pmm_plot_axes_default(pmm_plot_axes *a);

/* Sets the axes of panel (0..rows*cols-1); xlabel and ylabel must be given
 * (non-empty): every axis of a pmm figure says what it shows. */
int pmm_plot_set_axes(pmm_plot *p, int panel, const pmm_plot_axes *a);

/* How a series is drawn. */
enum pmm_plot_draw {
	PMM_PLOT_LINE = 1,          /* a line through the points (NaN breaks it) */
	PMM_PLOT_MARKERS = 2,       /* a marker at each point */
	PMM_PLOT_LINE_MARKERS = 3,  /* both */
	PMM_PLOT_THIN = 4           /* flag: a thin solid line (references, not data) */
};

/* Adds a series to panel: n points (x[i], y[i]), copied; non-finite points
 * are left out (and break a line). style (0, 1, ...) chooses line pattern,
 * marker and colour together, modulo PMM_PLOT_STYLES; give the same style
 * to the data, curve and residuals of one condition. label (NULL: not in the
 * legend) is UTF-8. Returns PMM_OK, PMM_EINVAL, PMM_ENOMEM. */
int pmm_plot_add_series(pmm_plot *p, int panel, const char *label, const double *x,
			const double *y, size_t n, int draw, int style);

/* Number of series of a panel (for tests and callers that count). */
size_t pmm_plot_series_count(const pmm_plot *p, int panel);

/* Draws the figure into path, the format by its extension. Returns PMM_OK;
 * PMM_EINVAL (bad arguments, a panel without axes labels while it has
 * series); PMM_ENOTFOUND (unknown extension, or no installed PLplot device
 * for the format; err says which); PMM_EIO (the file cannot be written,
 * or the device wrote nothing); PMM_EFAILED (PLplot failed: err holds its
 * message). Panels without series and without axes are left blank. */
int pmm_plot_write(pmm_plot *p, const char *path, pmm_error *err);

/* What PLplot and its drivers printed during the last pmm_plot_write
 * (warnings, driver notes), "" when nothing; borrowed, NUL-terminated,
 * truncated to a few kilobytes. */
const char *pmm_plot_messages(const pmm_plot *p);

/* ---- fit plots (Figs. 3-12) from `pmm harmonics` CSV ---- */

enum pmm_plot_fit_kind {
	PMM_PLOT_FIT_DRIFT = 0,  /* mode A: X'0, Y'0, N'0 against beta */
	PMM_PLOT_FIT_RUDDER,     /* mode B: X'0, Y'0, N'0 against delta */
	PMM_PLOT_FIT_SWAY,       /* mode C: Y', N' out-of-phase against v'a, in-phase against v.'a */
	PMM_PLOT_FIT_YAW,        /* mode D: Y', N' out-of-phase against r'a, in-phase against r.'a */
	PMM_PLOT_FIT_SURGE,      /* mode F: X' out-of-phase against u'a, in-phase against u.'a */
	PMM_PLOT_FIT_ARM,        /* mode H: X'0, Y'0, N'0 against r', a family per (beta, delta) */
	PMM_PLOT_FIT_KIND_COUNT
};
/* drift and rudder also draw the drift-and-rudder runs (mode G): a family of
 * curves per rudder angle (drift) or drift angle (rudder), never on the
 * curves of modes A and B. */

/* "drift", "rudder", "sway", "yaw", "surge", "arm" (_name: NULL out of
 * range); _parse returns -1 for others. */
const char *pmm_plot_fit_kind_name(int kind);
int pmm_plot_fit_kind_parse(const char *name);

typedef struct pmm_plot_fit_opts {
	int kind;            /* enum pmm_plot_fit_kind */
	unsigned equations;  /* bit (1 << PMM_EQ_X) ...; 0: the kind's own (X, Y, N
			      * for drift and rudder, Y, N for sway and yaw, X for surge) */
	double eta;          /* drift, rudder: only runs at this eta (+-0.01); NaN:
			      * every eta, one series per (depth, eta). Default 1 */
	double beta;         /* sway, yaw: only runs at this drift angle, deg (+-0.5);
			      * NaN: every drift, a series per (depth, drift). Default 0 */
	int residuals;       /* 1 (default): a residual panel under each panel */
	int include_flagged; /* 1: also runs whose flags are not "ok" (default 0) */
	int samples;         /* points of each model curve (default 101, 2..10000) */
} pmm_plot_fit_opts;

void pmm_plot_fit_opts_default(pmm_plot_fit_opts *o, int kind);

/* What went into a fit figure. */
typedef struct pmm_plot_fit_info {
	size_t runs_used;      /* runs of the kind's mode plotted */
	size_t runs_flagged;   /* left out for their quality flags */
	size_t runs_filtered;  /* of the mode, left out by eta / beta */
	size_t runs_astern;    /* of the mode, left out: runs of an astern block (eta < 0
				* and no run of their h/T and Fn with eta >= 0), which the
				* ahead curves do not describe */
	size_t series_groups;  /* conditions (depth, eta or drift) plotted */
	size_t no_model;       /* of those, without a model condition: no curve */
	double no_model_h_T;   /* the first of those, for a message */
} pmm_plot_fit_info;

/* Builds the fit figure of kind o->kind from the harmonics CSV at path
 * (`pmm harmonics` default output: '#' comment lines, a header naming the
 * columns) and, when model is not NULL, the model's curves: the describing
 * function of the model over the cycle (docs/plots.md). Conditions are
 * matched to model conditions by h/T and Fn (nearest within 0.05). *out is
 * a new figure owned by the caller. Returns PMM_OK; PMM_EIO, PMM_EPARSE
 * (with file, line and column: a missing column, a number that is not one),
 * PMM_EDATA (no runs of the mode), PMM_EINVAL, PMM_ENOMEM. */
int pmm_plot_fit(const char *path, const pmm_model *model, const pmm_plot_fit_opts *o,
		 pmm_plot **out, pmm_plot_fit_info *info, pmm_error *err);

/* ---- manoeuvre plots (Figs. 13-19) from `pmm sim` CSV ---- */

enum pmm_plot_man_kind {
	PMM_PLOT_MAN_TRACK = 0,   /* x0 against y0: the turning trajectory */
	PMM_PLOT_MAN_HISTORY,     /* speed, yaw rate, heading (and drift) against time */
	PMM_PLOT_MAN_ZIGZAG,      /* heading and rudder angle against time */
	PMM_PLOT_MAN_SPIRAL,      /* steady r' against rudder angle */
	PMM_PLOT_MAN_KIND_COUNT
};

/* "track", "history", "zigzag", "spiral" (_name: NULL out of range);
 * _parse returns -1 for others. */
const char *pmm_plot_man_kind_name(int kind);
int pmm_plot_man_kind_parse(const char *name);

/* Units of the track axes. */
enum pmm_plot_length_unit { PMM_PLOT_UNIT_M = 0, PMM_PLOT_UNIT_KM, PMM_PLOT_UNIT_L, PMM_PLOT_UNIT_COUNT };
/* The track's length units "m", "km", "L" (ship lengths): _parse gives the
 * unit (-1 if unknown), _name the name (NULL out of range). */
int pmm_plot_length_unit_parse(const char *s);
const char *pmm_plot_length_unit_name(int unit);

typedef struct pmm_plot_man_opts {
	int kind;           /* enum pmm_plot_man_kind */
	int unit;           /* track: enum pmm_plot_length_unit (default L when the
			     * file gives the ship length, else m) */
	double lpp;         /* ship length, m, for unit L; NaN: from the file */
	const char *trials; /* a trials file (pmm/trials.h) to overlay, or NULL */
} pmm_plot_man_opts;

void pmm_plot_man_opts_default(pmm_plot_man_opts *o, int kind);

/* Builds a manoeuvre figure from n CSV files (one series group per file;
 * labels: the file's own condition line, else the file name). The columns
 * are docs/plots.md's (those of `pmm sim`). Returns as pmm_plot_fit. */
int pmm_plot_manoeuvre(const char *const *paths, size_t n, const pmm_plot_man_opts *o,
		       pmm_plot **out, pmm_error *err);

/* ---- sensitivity (docs/plots.md) ---- */

/* The figure of a `pmm sensitivity -f csv` table: the tactical diameter and
 * the 20/20 first overshoot against the radius of gyration, x'G and the rudder
 * rate, one series per depth. *out is the caller's (pmm_plot_free). Errors:
 * the table's own (file, line, field), PMM_ENOTFOUND for a missing column. */
int pmm_plot_sensitivity(const char *path, pmm_plot **out, pmm_error *err);

/* ---- replay (docs/plots.md) ---- */

/* The figure of a `pmm replay -o series` table: the measured and predicted
 * tracks, and heading, yaw rate, speed, drift angle and rudder against time.
 * *out is the caller's (pmm_plot_free). Errors: the table's own (file,
 * line, field), PMM_ENOTFOUND when it is not a replay series. */
int pmm_plot_replay(const char *path, pmm_plot **out, pmm_error *err);

/* ---- rows and residuals (docs/outputs.md) ---- */

/* The residual figure of a `pmm fit --write-rows` file: the residuals
 * against the fitted values, and the studentized residuals against the
 * leverage, with the zero line; one series per kind of row (steady, mean,
 * cos, sin, time). *out is the caller's (pmm_plot_free). Errors: the
 * table's own (file, line, field), PMM_ENOTFOUND for a missing column,
 * PMM_EDATA for a file without rows. */
int pmm_plot_rows(const char *path, pmm_plot **out, pmm_error *err);

#endif
