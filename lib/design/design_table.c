/* Designs from tables of named columns: a regression on any CSV (a
 * steady-force table, a textbook data set, the rows pmm fit --write-rows
 * wrote), its terms the columns and their products. The selection and the
 * reports then treat it as any campaign design (design.h). */
#include "csvtext.h"

#include <pmm/design.h>
#include <pmm/series.h>

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXTERMS 64
#define MAXFACT 8

/* One term: the product of nf columns (nf == 0: the constant 0). */
struct tterm {
	size_t col[MAXFACT];
	size_t nf;
};

struct reader {
	const char *path, *response, *terms;
	pmm_design *d;
	pmm_error *err;
	struct tterm t[MAXTERMS];
	size_t p, ycol, ncol;
	char **name;           /* header names, ncol */
	long header_line;
	double *x;             /* p */
	size_t nrow;
};

static int find_col(const struct reader *r, const char *s, size_t len, size_t *col)
{
	for (size_t j = 0; j < r->ncol; j++)
		if (strlen(r->name[j]) == len && !strncmp(r->name[j], s, len)) {
			*col = j;
			return 1;
		}
	return 0;
}

static int parse_term(struct reader *r, const char *tok, size_t len, struct tterm *t, char *canon,
		      size_t size)
{
	t->nf = 0;
	snprintf(canon, size, "%.*s", (int)len, tok);
	if (len == 1 && tok[0] == '0')
		return PMM_OK;
	if (find_col(r, tok, len, &t->col[0])) {
		t->nf = 1;
		return PMM_OK;
	}
	const char *p = tok, *end = tok + len;
	while (p <= end) {
		const char *q = memchr(p, '*', (size_t)(end - p));
		if (!q)
			q = end;
		if (t->nf == MAXFACT)
			return pmm_error_set(r->err, PMM_EDATA, r->path, r->header_line, 0,
					     "term '%.*s': more than %d factors", (int)len, tok, MAXFACT);
		if (q == p || !find_col(r, p, (size_t)(q - p), &t->col[t->nf]))
			return pmm_error_set(r->err, PMM_ENOTFOUND, r->path, r->header_line, 0,
					     "term '%.*s': no column '%.*s' in the header (terms are column names, "
					     "their products joined by '*', or the constant 0)",
					     (int)len, tok, (int)(q - p), p);
		t->nf++;
		p = q + 1;
	}
	return PMM_OK;
}

static int on_header(struct reader *r, long line, char **field, size_t nfield)
{
	r->header_line = line;
	r->ncol = nfield;
	r->name = calloc(nfield ? nfield : 1, sizeof *r->name);
	if (!r->name)
		return pmm_error_set(r->err, PMM_ENOMEM, r->path, line, 0, "out of memory");
	for (size_t j = 0; j < nfield; j++)
		if (!(r->name[j] = strdup(field[j])))
			return pmm_error_set(r->err, PMM_ENOMEM, r->path, line, 0, "out of memory");
	if (!find_col(r, r->response, strlen(r->response), &r->ycol))
		return pmm_error_set(r->err, PMM_ENOTFOUND, r->path, line, 0,
				     "no response column '%s' in the header", r->response);
	pmm_term zero[MAXTERMS];
	char canon[MAXTERMS][PMM_TABLE_NAME_MAX];
	memset(zero, 0, sizeof zero);
	for (const char *s = r->terms; *s;) {
		while (*s && isspace((unsigned char)*s))
			s++;
		if (!*s)
			break;
		const char *e = s;
		while (*e && !isspace((unsigned char)*e))
			e++;
		if (r->p == MAXTERMS)
			return pmm_error_set(r->err, PMM_EDATA, r->path, line, 0, "more than %d terms", MAXTERMS);
		if ((size_t)(e - s) >= PMM_TABLE_NAME_MAX)
			return pmm_error_set(r->err, PMM_EDATA, r->path, line, 0, "term '%.*s' longer than %d characters",
					     (int)(e - s), s, PMM_TABLE_NAME_MAX - 1);
		int st = parse_term(r, s, (size_t)(e - s), &r->t[r->p], canon[r->p], sizeof canon[r->p]);
		if (st != PMM_OK)
			return st;
		for (size_t j = 0; j < r->p; j++)
			if (!strcmp(canon[j], canon[r->p]))
				return pmm_error_set(r->err, PMM_EDATA, r->path, line, 0, "term '%s' given twice", canon[j]);
		r->p++;
		s = e;
	}
	if (r->p == 0)
		return pmm_error_set(r->err, PMM_EDATA, r->path, line, 0, "no terms given");
	r->d = pmm_design_new(PMM_EQ_NONE, zero, r->p);
	r->x = malloc(r->p * sizeof *r->x);
	if (!r->d || !r->x)
		return pmm_error_set(r->err, PMM_ENOMEM, r->path, line, 0, "out of memory");
	r->d->named = 1;
	for (size_t j = 0; j < r->p; j++) {
		char *nm = strdup(canon[j]);
		if (!nm)
			return pmm_error_set(r->err, PMM_ENOMEM, r->path, line, 0, "out of memory");
		free(r->d->name[j]);
		r->d->name[j] = nm;
	}
	return PMM_OK;
}

static int cell(const struct reader *r, long line, char **field, size_t j, double *v)
{
	if (pmm_number_parse(field[j], strlen(field[j]), v) != 0)
		return pmm_error_set(r->err, PMM_EPARSE, r->path, line, (long)j + 1,
				     "column '%s': expected a finite number, found '%s'", r->name[j], field[j]);
	return PMM_OK;
}

static int on_row(void *user, long line, char **field, size_t nfield)
{
	struct reader *r = user;
	if (!r->name)
		return on_header(r, line, field, nfield);
	if (nfield != r->ncol)
		return pmm_error_set(r->err, PMM_EPARSE, r->path, line, 0,
				     "%zu fields where the header (line %ld) names %zu columns", nfield,
				     r->header_line, r->ncol);
	double y;
	int st = cell(r, line, field, r->ycol, &y);
	for (size_t j = 0; st == PMM_OK && j < r->p; j++) {
		double v = 1;
		for (size_t k = 0; st == PMM_OK && k < r->t[j].nf; k++) {
			double c;
			st = cell(r, line, field, r->t[j].col[k], &c);
			v *= c;
		}
		r->x[j] = v;
	}
	if (st != PMM_OK)
		return st;
	pmm_row_info info = {.run = (int)r->nrow, .kind = 'm'};
	r->nrow++;
	if (pmm_design_add_row(r->d, r->x, y, info) != PMM_OK)
		return pmm_error_set(r->err, PMM_ENOMEM, r->path, line, 0, "out of memory");
	return PMM_OK;
}

int pmm_design_read_table(const char *path, const char *response, const char *terms,
			  pmm_design **out, pmm_error *err)
{
	if (out)
		*out = NULL;
	if (!path || !response || !terms || !out)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "table: no path, response, terms or result");
	struct reader r = {.path = path, .response = response, .terms = terms, .err = err};
	int st = pmm_csv_each_row(path, on_row, &r, err);
	if (st == PMM_OK && !r.name)
		st = pmm_error_set(err, PMM_EPARSE, path, 0, 0, "no header row (an empty table)");
	if (r.name)
		for (size_t j = 0; j < r.ncol; j++)
			free(r.name[j]);
	free(r.name);
	free(r.x);
	if (st != PMM_OK) {
		pmm_design_free(r.d);
		return st;
	}
	*out = r.d;
	return PMM_OK;
}
