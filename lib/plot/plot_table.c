/* CSV tables for the plot builders: the outputs of pmm harmonics and pmm sim
 * read whole (they are small: one row per run, or per recorded instant),
 * cells kept as text and a column parsed into numbers only when a builder
 * asks for it, so that an error names the line and field of the first bad
 * number of a column the plot actually uses. */
#include "csvtext.h"
#include "textio.h"
#include "plot_private.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct loader {
	pmm_plot_table *t;
	size_t cap;
	pmm_error *err;
	int side_col;  /* the "side" column, or -1 */
};

static int grow_rows(struct loader *ld)
{
	pmm_plot_table *t = ld->t;
	if (t->nrow < ld->cap)
		return PMM_OK;
	size_t cap = ld->cap ? 2 * ld->cap : 64;
	char **cell = realloc(t->cell, cap * t->ncol * sizeof *cell);
	if (!cell)
		return PMM_ENOMEM;
	t->cell = cell;
	long *line = realloc(t->line, cap * sizeof *line);
	if (!line)
		return PMM_ENOMEM;
	t->line = line;
	size_t *block = realloc(t->block, cap * sizeof *block);
	if (!block)
		return PMM_ENOMEM;
	t->block = block;
	ld->cap = cap;
	return PMM_OK;
}

static int take_header(pmm_plot_table *t, char **field, size_t n)
{
	t->name = calloc(n, sizeof *t->name);
	t->num = calloc(n, sizeof *t->num);
	if (!t->name || !t->num)
		return PMM_ENOMEM;
	t->ncol = n;
	for (size_t j = 0; j < n; j++)
		if (!(t->name[j] = strdup(field[j])))
			return PMM_ENOMEM;
	return PMM_OK;
}

static int same_as_header(const pmm_plot_table *t, char **field, size_t n)
{
	if (n != t->ncol)
		return 0;
	for (size_t j = 0; j < n; j++)
		if (strcmp(field[j], t->name[j]))
			return 0;
	return 1;
}

static int new_block(pmm_plot_table *t, long line)
{
	long *bl = realloc(t->block_line, (t->nblock + 1) * sizeof *bl);
	if (!bl)
		return PMM_ENOMEM;
	t->block_line = bl;
	bl[t->nblock++] = line;
	return PMM_OK;
}

static int on_row(void *user, long line, char **field, size_t n)
{
	struct loader *ld = user;
	pmm_plot_table *t = ld->t;
	if (!t->name) {
		t->header_line = line;
		int st = take_header(t, field, n);
		ld->side_col = pmm_plot_table_find(t, "side");
		return st == PMM_OK ? new_block(t, line) : st;
	}
	if (same_as_header(t, field, n))
		return new_block(t, line);
	/* a change of side starts a block (pmm sim writes both in one table) */
	if (ld->side_col >= 0 && t->nrow > 0 && t->block[t->nrow - 1] == t->nblock - 1 &&
	    (size_t)ld->side_col < n &&
	    strcmp(t->cell[(t->nrow - 1) * t->ncol + (size_t)ld->side_col], field[ld->side_col])) {
		int st = new_block(t, line);
		if (st != PMM_OK)
			return st;
	}
	if (n > t->ncol)
		return pmm_error_set(ld->err, PMM_EPARSE, t->path, line, (long)t->ncol + 1,
				     "%zu fields where the header names %zu columns", n, t->ncol);
	if (grow_rows(ld) != PMM_OK)
		return PMM_ENOMEM;
	char **row = t->cell + t->nrow * t->ncol;
	for (size_t j = 0; j < t->ncol; j++)
		row[j] = NULL;
	t->block[t->nrow] = t->nblock - 1;
	t->line[t->nrow++] = line;
	for (size_t j = 0; j < t->ncol; j++)
		if (!(row[j] = strdup(j < n ? field[j] : "")))
			return PMM_ENOMEM;
	return PMM_OK;
}

/* The '#' lines: sim files state their condition and side there. */
static int grow_comments(pmm_plot_table *t, size_t *cap)
{
	if (t->ncomment < *cap)
		return PMM_OK;
	size_t nc = *cap ? 2 * *cap : 8;
	char **c = realloc(t->comment, nc * sizeof *c);
	if (!c)
		return PMM_ENOMEM;
	t->comment = c;
	long *l = realloc(t->comment_line, nc * sizeof *l);
	if (!l)
		return PMM_ENOMEM;
	t->comment_line = l;
	*cap = nc;
	return PMM_OK;
}

static int read_comments(pmm_plot_table *t, FILE *f, pmm_error *err)
{
	char *line = NULL;
	size_t cap = 0, ncap = 0, total = 0;
	ssize_t len;
	long lineno = 0;
	pmm_text_limits lim;
	int st = pmm_text_limits_get(&lim, err);
	while (st == PMM_OK &&
	       (len = pmm_text_getline(&line, &cap, f, &lim, t->path, lineno + 1, &total, err)) != 0) {
		if (len < 0) {
			st = (int)len;
			break;
		}
		lineno++;
		if (lineno == 1 && len >= 3 && !memcmp(line, "\xEF\xBB\xBF", 3)) {
			memmove(line, line + 3, (size_t)len - 2);  /* a UTF-8 byte-order mark */
			len -= 3;
		}
		if (line[0] != '#')
			continue;
		while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r'))
			line[--len] = '\0';
		if ((st = grow_comments(t, &ncap)) != PMM_OK)
			break;
		const char *s = line + 1;
		while (*s == ' ')
			s++;
		if (!(t->comment[t->ncomment] = strdup(s))) {
			st = PMM_ENOMEM;
			break;
		}
		t->comment_line[t->ncomment++] = lineno;
	}
	free(line);
	return st;
}

int pmm_plot_table_read(const char *path, pmm_plot_table **out, pmm_error *err)
{
	if (!path || !out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "no table path");
	*out = NULL;
	pmm_plot_table *t = calloc(1, sizeof *t);
	if (!t || !(t->path = strdup(path))) {
		free(t);
		return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	}
	FILE *f;
	int st = pmm_text_open(path, NULL, NULL, &f, err);
	if (st != PMM_OK) {
		pmm_plot_table_free(t);
		return st;
	}
	st = read_comments(t, f, err);
	fclose(f);
	struct loader ld = {t, 0, err, -1};
	if (st == PMM_OK)
		st = pmm_csv_each_row(path, on_row, &ld, err);
	if (st == PMM_ENOMEM && (!err || err->code != PMM_ENOMEM))
		pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	if (st == PMM_OK && !t->name)
		st = pmm_error_set(err, PMM_EPARSE, path, 0, 0, "no header row (the file is empty)");
	if (st != PMM_OK) {
		pmm_plot_table_free(t);
		return st;
	}
	*out = t;
	return PMM_OK;
}

void pmm_plot_table_free(pmm_plot_table *t)
{
	if (!t)
		return;
	if (t->cell)
		for (size_t i = 0; i < t->nrow * t->ncol; i++)
			free(t->cell[i]);
	for (size_t j = 0; t->name && j < t->ncol; j++) {
		free(t->name[j]);
		free(t->num[j]);
	}
	for (size_t i = 0; i < t->ncomment; i++)
		free(t->comment[i]);
	free(t->comment);
	free(t->comment_line);
	free(t->cell);
	free(t->line);
	free(t->block);
	free(t->block_line);
	free(t->name);
	free(t->num);
	free(t->path);
	free(t);
}

int pmm_plot_table_find(const pmm_plot_table *t, const char *name)
{
	for (size_t j = 0; j < t->ncol; j++)
		if (!strcmp(t->name[j], name))
			return (int)j;
	return -1;
}

/* A whole field as a number: empty and "nan" are NaN (pmm harmonics writes
 * NaN for the columns a mode has no value for); anything else must parse. */
static int parse_cell(const char *s, double *v)
{
	while (*s == ' ')
		s++;
	if (!*s || !strcmp(s, "nan") || !strcmp(s, "-nan") || !strcmp(s, "NaN")) {
		*v = NAN;
		return 0;
	}
	char *end;
	errno = 0;
	*v = strtod(s, &end);
	if (end == s || errno == ERANGE)
		return -1;
	while (*end == ' ')
		end++;
	return *end ? -1 : 0;
}

int pmm_plot_table_numbers(pmm_plot_table *t, const char *name, const double **out,
			   pmm_error *err)
{
	int j = pmm_plot_table_find(t, name);
	if (j < 0)
		return pmm_error_set(err, PMM_ENOTFOUND, t->path, t->header_line, 0,
				     "no column '%s' in the header", name);
	if (!t->num[j]) {
		double *v = malloc((t->nrow ? t->nrow : 1) * sizeof *v);
		if (!v)
			return pmm_error_set(err, PMM_ENOMEM, t->path, 0, 0, "out of memory");
		for (size_t i = 0; i < t->nrow; i++)
			if (parse_cell(t->cell[i * t->ncol + (size_t)j], &v[i])) {
				int st = pmm_error_set(err, PMM_EPARSE, t->path, t->line[i], j + 1,
						       "column '%s': expected a number, found '%s'", name,
						       t->cell[i * t->ncol + (size_t)j]);
				free(v);
				return st;
			}
		t->num[j] = v;
	}
	*out = t->num[j];
	return PMM_OK;
}

const char *pmm_plot_table_comment_before(const pmm_plot_table *t, long line, const char *prefix)
{
	const char *found = NULL;
	size_t n = strlen(prefix);
	for (size_t i = 0; i < t->ncomment && t->comment_line[i] < line; i++)
		if (!strncmp(t->comment[i], prefix, n))
			found = t->comment[i];
	return found;
}

const char *pmm_plot_table_text(const pmm_plot_table *t, size_t row, int col)
{
	if (row >= t->nrow || col < 0 || (size_t)col >= t->ncol)
		return "";
	return t->cell[row * t->ncol + (size_t)col];
}

int pmm_plot_table_for_figure(const char *path, pmm_plot **out, pmm_plot_table **t, pmm_error *err)
{
	if (!path || !out)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	*out = NULL;
	return pmm_plot_table_read(path, t, err);
}

int pmm_plot_table_columns(pmm_plot_table *t, const pmm_plot_column_ *c, size_t n, pmm_error *err)
{
	int st = PMM_OK;
	for (size_t k = 0; st == PMM_OK && k < n; k++)
		st = pmm_plot_table_numbers(t, c[k].name, c[k].v, err);
	return st;
}

int pmm_plot_table_figure_done(const char *path, pmm_plot_table *t, pmm_plot *p, int st, const char *title,
			       pmm_plot **out, pmm_error *err)
{
	if (st == PMM_OK)
		st = pmm_plot_set_title(p, title);
	pmm_plot_table_free(t);
	if (st != PMM_OK) {
		pmm_plot_free(p);
		if (st == PMM_ENOMEM)
			pmm_error_set(err, st, path, 0, 0, "out of memory");
		return st;
	}
	*out = p;
	return PMM_OK;
}
