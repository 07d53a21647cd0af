/* Private to lib/plot*.c: the retained figure that pmm_plot builds and
 * plot_render.c draws, and a small reader for CSV tables with a header of
 * column names (the outputs of pmm harmonics and pmm sim) whose columns are
 * parsed as numbers on demand, with the file, line and column of a bad one. */
#ifndef PMM_PLOT_PRIVATE_H
#define PMM_PLOT_PRIVATE_H

#include <pmm/plot.h>

#include <stddef.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

struct pmm_plot_series {
	char *label;   /* NULL: not in the legend */
	int draw;      /* enum pmm_plot_draw */
	int style;
	size_t n;
	double *x, *y;
};

struct pmm_plot_panel {
	int has_axes;
	char *xlabel, *ylabel, *title;
	double range[4]; /* xmin, xmax, ymin, ymax; NaN = auto */
	int equal, zero_line, legend;
	struct pmm_plot_series *s;
	size_t ns, cap;
};

#define PMM_PLOT_MESSAGES_MAX 4096

struct pmm_plot {
	int rows, cols;
	double row_weight[8];
	int width, height;
	char *title;
	struct pmm_plot_panel *panel;
	char messages[PMM_PLOT_MESSAGES_MAX];
};

/* plot_render.c: draws p with PLplot device dev into path (format fmt). */
int pmm_plot_render(pmm_plot *p, const char *dev, int fmt, const char *path, pmm_error *err);

/* ---- tables ---- */

typedef struct pmm_plot_table {
	char *path;
	size_t nrow, ncol;
	char **name;     /* ncol column names, trimmed */
	char **cell;     /* nrow * ncol, row-major; "" for missing trailing fields */
	long *line;      /* nrow: the file line of each row */
	size_t *block;   /* nrow: the block of each row (a repeated header starts one) */
	long *block_line;/* nblock: the line of each block's header */
	size_t nblock;
	long header_line;
	double **num;    /* ncol: parsed columns (NULL until asked for) */
	char **comment;  /* every '#' line, without the '#' and leading blanks */
	long *comment_line;
	size_t ncomment;
} pmm_plot_table;

/* Reads a CSV table: '#' lines (kept as comments) and blank lines skipped,
 * the first other row the header; a later row equal to the header, or a
 * change in the value of a column named "side", starts a new block (one per
 * side of a pmm sim run). Returns PMM_OK with *out (free with
 * pmm_plot_table_free), PMM_EIO, PMM_EPARSE (ragged rows, no header),
 * PMM_ENOMEM. */
int pmm_plot_table_read(const char *path, pmm_plot_table **out, pmm_error *err);
void pmm_plot_table_free(pmm_plot_table *t);

/* The start of a figure built from one table: checks path and out, sets
 * *out to NULL and reads the table into *t (as pmm_plot_table_read). */
int pmm_plot_table_for_figure(const char *path, pmm_plot **out, pmm_plot_table **t, pmm_error *err);

/* The end of such a figure p (NULL if never made) at status st: its title
 * when st is PMM_OK, table t freed; p handed out in *out, or freed with the
 * error kept ("out of memory" at path for PMM_ENOMEM). Returns the status. */
int pmm_plot_table_figure_done(const char *path, pmm_plot_table *t, pmm_plot *p, int st, const char *title,
			       pmm_plot **out, pmm_error *err);

/* The index of the column named name, or -1. */
int pmm_plot_table_find(const pmm_plot_table *t, const char *name);

/* The column named name as numbers ("nan" and empty fields read as NaN);
 * borrowed, nrow values. PMM_ENOTFOUND (err: the file and the missing
 * column) or PMM_EPARSE (err: file, line, field of the first field that is
 * not a number). */
int pmm_plot_table_numbers(pmm_plot_table *t, const char *name, const double **out,
			   pmm_error *err);

/* Several columns as numbers: *c[k].v is the column named c[k].name (as
 * pmm_plot_table_numbers), in order, up to the first that fails. */
typedef struct pmm_plot_column_ {
	const char *name;
	const double **v;
} pmm_plot_column_;
int pmm_plot_table_columns(pmm_plot_table *t, const pmm_plot_column_ *c, size_t n, pmm_error *err);

/* The last comment before line that starts with prefix (after the '#'),
 * or NULL. */
const char *pmm_plot_table_comment_before(const pmm_plot_table *t, long line, const char *prefix);

/* The text of a cell (borrowed). */
const char *pmm_plot_table_text(const pmm_plot_table *t, size_t row, int col);

#pragma GCC visibility pop

#endif
