/* Row-by-row reading of small text CSV files with libcsv. Lines are fed to
 * the parser one at a time so that every row knows its line number; a row
 * ends in libcsv's row callback, where the collected fields are handed on.
 * A UTF-8 byte-order mark at the start of the file is skipped. */
#include "csvtext.h"
#include "grow.h"
#include "textio.h"

#include <csv.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rows {
	char **field;
	size_t n, cap;
	long line, row_line;
	pmm_csv_row_fn fn;
	void *user;
	int status;
	int delim_set;
};

static void on_field(void *s, size_t len, void *data)
{
	struct rows *r = data;
	if (r->status != PMM_OK)
		return;
	char **f = pmm_grow(r->field, r->n, &r->cap, sizeof *f, 16);
	if (!f) {
		r->status = PMM_ENOMEM;
		return;
	}
	r->field = f;
	const char *p = s ? s : "";
	if (!s)
		len = 0;
	while (len && (p[len - 1] == ' ' || p[len - 1] == '\t' || p[len - 1] == '\r'))
		len--;
	char *d = malloc(len + 1);
	if (!d) {
		r->status = PMM_ENOMEM;
		return;
	}
	memcpy(d, p, len);
	d[len] = '\0';
	if (r->n == 0)
		r->row_line = r->line;
	r->field[r->n++] = d;
}

static void on_row(int c, void *data)
{
	struct rows *r = data;
	if (r->status == PMM_OK && r->n > 0)
		r->status = r->fn(r->user, r->row_line, r->field, r->n);
	for (size_t i = 0; i < r->n; i++)
		free(r->field[i]);
	r->n = 0;
}

static char detect(const char *s)
{
	size_t c = 0, sc = 0, t = 0;
	for (; *s; s++) {
		c += *s == ',';
		sc += *s == ';';
		t += *s == '\t';
	}
	return sc > c && sc >= t ? ';' : (t > c && t > sc ? '\t' : ',');
}

int pmm_csv_each_row(const char *path, pmm_csv_row_fn fn, void *user, pmm_error *err)
{
	pmm_text_limits lim;
	FILE *fp;
	int st = pmm_text_limits_get(&lim, err);
	if (st == PMM_OK)
		st = pmm_text_open(path, &lim, NULL, &fp, err);
	if (st != PMM_OK)
		return st;
	struct csv_parser p;
	if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI) != 0) {
		fclose(fp);
		return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	}
	struct rows r = {.fn = fn, .user = user, .status = PMM_OK};
	char *line = NULL;
	size_t cap = 0, total = 0;
	ssize_t len;
	int in_quote_row = 0;
	while (r.status == PMM_OK &&
	       (len = pmm_text_getline(&line, &cap, fp, &lim, path, r.line + 1, &total, err)) != 0) {
		if (len < 0) {
			r.status = (int)len;
			break;
		}
		r.line++;
		if (r.line == 1 && len >= 3 && !memcmp(line, "\xEF\xBB\xBF", 3)) {
			/* a spreadsheet's UTF-8 byte-order mark ("CSV UTF-8") */
			memmove(line, line + 3, (size_t)len - 2);
			len -= 3;
		}
		if (!in_quote_row) {
			if (line[0] == '#')
				continue;
			size_t k = 0;
			while (line[k] == ' ' || line[k] == '\t' || line[k] == '\r' || line[k] == '\n')
				k++;
			if (line[k] == '\0')
				continue;
			if (!r.delim_set) {
				csv_set_delim(&p, (unsigned char)detect(line));
				r.delim_set = 1;
			}
		}
		if (csv_parse(&p, line, (size_t)len, on_field, on_row, &r) != (size_t)len) {
			if (r.status == PMM_OK)
				r.status = pmm_error_set(err, PMM_EPARSE, path, r.line, 0, "CSV syntax error: %s",
							 csv_strerror(csv_error(&p)));
			break;
		}
		/* a quoted field runs on to the next line while the quotes seen in
		 * the row are odd in number ("" inside a field counts twice); the
		 * fields delivered so far (r.n) miss a first field that runs on,
		 * whose next line would then be skipped as a comment or blank */
		for (ssize_t k = 0; k < len; k++)
			in_quote_row ^= line[k] == '"';
	}
	if (r.status == PMM_OK && csv_fini(&p, on_field, on_row, &r) != 0 && r.status == PMM_OK)
		r.status = pmm_error_set(err, PMM_EPARSE, path, r.line, 0,
					 "unterminated quoted field at the end of the file");
	if (r.status == PMM_ENOMEM && err && err->code != PMM_ENOMEM)
		pmm_error_set(err, PMM_ENOMEM, path, r.line, 0, "out of memory");
	for (size_t i = 0; i < r.n; i++)
		free(r.field[i]);
	free(r.field);
	free(line);
	csv_free(&p);
	fclose(fp);
	return r.status;
}
