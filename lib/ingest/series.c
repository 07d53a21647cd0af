/* The time-series CSV reader: streams a PMM run log through libcsv one line
 * at a time, keeping only the requested columns as arrays of doubles.
 *
 * Feeding libcsv line by line costs little and buys exact line numbers for
 * every message (libcsv itself does not count lines, and drops blank lines),
 * and lets comment lines be skipped before libcsv sees them. The file is read
 * in blocks, so memory is the columns kept plus one block. */
#include <pmm/series.h>

#include "grow.h"
#include "textio.h"

#include <csv.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The read block. The fuzz build makes it small (-DPMM_SERIES_BLOCK=4096),
 * both because a 1 MiB allocation per read dominates a run under ASan and so
 * that lines longer than a block are common there. */
#ifdef PMM_SERIES_BLOCK
#define BLOCK ((size_t)PMM_SERIES_BLOCK)
#else
#define BLOCK (1u << 20)
#endif

/* A growing list of strings (the header names, the units row). */
struct strlist {
	char **v;
	size_t n, cap;
};

/* The state shared with libcsv's callbacks while reading one file. */
struct reader {
	const char *path;
	long line;          /* current physical line */
	int in_header;
	char delim;
	pmm_series_format fmt;
	char dec;           /* decimal mark */
	int blank_sep;      /* fields separated by runs of blanks */
	int units_pending;  /* the next line is the units row */
	int bom;
	long header_line, data_line;
	struct strlist head; /* the header's names */
	struct strlist units;
	struct strlist *target; /* where header_field appends */
	/* data */
	const int *map;     /* map[field] = requested column or -1 */
	size_t nfield;
	size_t field;       /* index of the next field in the current row */
	size_t nrow, cap;
	size_t file_size;   /* for the first estimate of the row count */
	double **col;
	size_t ncol;
	uint32_t *lines;
	int status;
	pmm_error *err;
	pmm_text_limits lim;  /* line length and header size (textio.h) */
	size_t header_bytes;  /* read before the header row ended */
};

static int fail(struct reader *r, int code, long col, const char *fmt, const char *a,
		const char *b)
{
	if (r->status == PMM_OK)
		pmm_error_set(r->err, code, r->path, r->line, col, fmt, a, b);
	r->status = code;
	return code;
}

static char *dup_field(const char *s, size_t len)
{
	while (len > 0 && (*s == ' ' || *s == '\t')) {
		s++;
		len--;
	}
	while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t' || s[len - 1] == '\r'))
		len--;
	char *d = malloc(len + 1);
	if (d) {
		memcpy(d, s, len);
		d[len] = '\0';
	}
	return d;
}

static int strlist_add(struct strlist *l, char *s)
{
	if (!s)
		return PMM_ENOMEM;
	char **v = pmm_grow(l->v, l->n, &l->cap, sizeof *v, 16);
	if (!v) {
		free(s);
		return PMM_ENOMEM;
	}
	l->v = v;
	l->v[l->n++] = s;
	return PMM_OK;
}

static void strlist_free(struct strlist *l)
{
	for (size_t i = 0; i < l->n; i++)
		free(l->v[i]);
	free(l->v);
	l->v = NULL;
	l->n = l->cap = 0;
}

static void header_field(void *field, size_t len, void *data)
{
	struct reader *r = data;
	if (r->status != PMM_OK)
		return;
	char *name = dup_field(field ? field : "", field ? len : 0);
	if (strlist_add(r->target, name) != PMM_OK)
		fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
}

static void header_row(int c, void *data)
{
	struct reader *r = data;
	r->in_header = 0;
}

/* Asks for transparent huge pages on a large column: first-touch page faults
 * otherwise cost as much as the parsing on some virtual machines. */
static void advise_huge(void *p, size_t bytes)
{
#ifdef MADV_HUGEPAGE
	const uintptr_t huge = (uintptr_t)1 << 21;
	uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
	uintptr_t b = ((uintptr_t)p + bytes) & ~(huge - 1);
	if (b > a)
		madvise((void *)a, b - a, MADV_HUGEPAGE);
#else
	(void)p;
	(void)bytes;
#endif
}

/* Makes room for more rows. The first call sizes the columns from the file
 * size and the length of the first data line, so that a typical log needs no
 * reallocation at all; later calls double. */
static int grow(struct reader *r, size_t first_line_len)
{
	size_t cap = r->cap ? 2 * r->cap : r->file_size / (first_line_len + 1) * 21 / 20 + 64;
	for (size_t j = 0; j < r->ncol; j++) {
		double *c = realloc(r->col[j], cap * sizeof *c);
		if (!c)
			return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
		r->col[j] = c;
		advise_huge(c, cap * sizeof *c);
	}
	uint32_t *l = realloc(r->lines, cap * sizeof *l);
	if (!l)
		return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	r->lines = l;
	r->cap = cap;
	return PMM_OK;
}

static void data_field(void *field, size_t len, void *data)
{
	struct reader *r = data;
	size_t f = r->field++;
	if (r->status != PMM_OK || f >= r->nfield)
		return;
	int j = r->map[f];
	if (j < 0)
		return;
	const char *s = field ? field : "";
	double v;
	if (pmm_number_parse_dec(s, field ? len : 0, r->dec, &v) == 0) {
		r->col[j][r->nrow] = v;
		return;
	}
	char shown[48];
	size_t n = len < sizeof shown - 1 ? len : sizeof shown - 1;
	memcpy(shown, s, n);
	shown[n] = '\0';
	size_t k = 0;
	while (k < len && (s[k] == ' ' || s[k] == '\t'))
		k++;
	if (k == len || !field)
		fail(r, PMM_EPARSE, (long)f + 1, "empty field in column '%s'%s: expected a number",
		     r->head.v[f], "");
	else
		fail(r, PMM_EPARSE, (long)f + 1,
		     "column '%s': expected a finite decimal number, found '%s'", r->head.v[f], shown);
}

static void data_row(int c, void *data)
{
	struct reader *r = data;
	if (r->status == PMM_OK && r->field != r->nfield) {
		char got[32], want[32];
		snprintf(got, sizeof got, "%zu", r->field);
		snprintf(want, sizeof want, "%zu", r->nfield);
		fail(r, PMM_EPARSE, (long)(r->field < r->nfield ? r->field : r->nfield) + 1,
		     "ragged row: %s fields where the header has %s", got, want);
	}
	if (r->status == PMM_OK) {
		r->lines[r->nrow] = r->line > (long)UINT32_MAX ? UINT32_MAX : (uint32_t)r->line;
		r->nrow++;
		/* libcsv ends a row at a bare CR too, so one line may hold several
		 * rows: room for the next one before its first field */
		if (r->nrow == r->cap)
			grow(r, 0);
	}
	r->field = 0;
}

static int is_blank_char(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

/* The next blank-separated token of [*s, e): its start (NULL at the end),
 * with *s moved past it. */
static const char *blank_token(const char **s, const char *e)
{
	const char *p = *s;
	while (p < e && is_blank_char(*p))
		p++;
	if (p == e) {
		*s = p;
		return NULL;
	}
	const char *q = p;
	while (q < e && !is_blank_char(*q))
		q++;
	*s = q;
	return p;
}

/* The number of fields of a blank-separated line, a bracketed unit ("[N]",
 * "(deg)") counting with the name before it. */
static size_t count_blank_fields(const char *s, size_t len)
{
	size_t n = 0;
	const char *e = s + len, *tok;
	while ((tok = blank_token(&s, e)))
		if (n == 0 || (*tok != '[' && *tok != '('))
			n++;
	return n;
}

/* The delimiter of the header line: the most frequent of , ; tab outside
 * quotes; ' ' (runs of blanks) when there is none of them but several
 * blank-separated fields. */
static char detect_delimiter(const char *s, size_t len)
{
	size_t comma = 0, semi = 0, tab = 0;
	int quoted = 0;
	for (size_t i = 0; i < len; i++) {
		if (s[i] == '"')
			quoted = !quoted;
		else if (!quoted && s[i] == ',')
			comma++;
		else if (!quoted && s[i] == ';')
			semi++;
		else if (!quoted && s[i] == '\t')
			tab++;
	}
	if (semi > comma && semi >= tab)
		return ';';
	if (tab > comma && tab > semi)
		return '\t';
	if (comma == 0 && count_blank_fields(s, len) > 1)
		return ' ';  /* blank-aligned columns */
	return ',';
}

static int is_blank_line(const char *s, size_t len)
{
	for (size_t i = 0; i < len; i++)
		if (s[i] != ' ' && s[i] != '\t' && s[i] != '\r')
			return 0;
	return 1;
}

static int csv_failed(struct reader *r, struct csv_parser *p)
{
	if (r->status != PMM_OK)
		return r->status;
	if (csv_error(p) != 0)
		return fail(r, PMM_EPARSE, 0, "CSV syntax error: %s%s", csv_strerror(csv_error(p)), "");
	return PMM_OK;
}

/* The requested column index of each header field, checking for missing and
 * duplicated names. */
static int build_map(struct reader *r, const char *const *names, size_t nnames, int *map)
{
	for (size_t f = 0; f < r->head.n; f++)
		map[f] = -1;
	for (size_t j = 0; j < nnames; j++) {
		int found = -1;
		long num = pmm_series_column_number(names[j]);
		if (num > 0) {
			if ((size_t)num > r->head.n) {
				char have[32];
				snprintf(have, sizeof have, "%zu", r->head.n);
				return fail(r, PMM_ENOTFOUND, 0, "no column %s: the file has %s columns",
					    names[j], have);
			}
			if (map[num - 1] >= 0)
				return fail(r, PMM_EDATA, num, "column %s is asked for twice%s", names[j], "");
			map[num - 1] = (int)j;
			continue;
		}
		for (size_t f = 0; f < r->head.n; f++) {
			if (strcmp(r->head.v[f], names[j]) != 0)
				continue;
			if (found >= 0) {
				char col[32];
				snprintf(col, sizeof col, "%zu", f + 1);
				return fail(r, PMM_EDATA, (long)f + 1,
					    "column '%s' appears twice in the header (again as field %s)",
					    names[j], col);
			}
			found = (int)f;
		}
		if (found < 0)
			return fail(r, PMM_ENOTFOUND, 0, "no column '%s' in the header%s", names[j], "");
		map[found] = (int)j;
	}
	return PMM_OK;
}

/* The fast path for blank-aligned columns (separator = whitespace): fields
 * are separated by any run of blanks, leading blanks ignored, no quoting. */
static int split_blank(struct reader *r, const char *s, size_t len)
{
	const char *end = s + len;
	size_t f = 0;
	for (;;) {
		while (s < end && (*s == ' ' || *s == '\t' || *s == '\r'))
			s++;
		if (s == end)
			break;
		int j = f < r->nfield ? r->map[f] : -1;
		const char *fe;
		if (j >= 0) {
			const char *q = pmm_number_scan_dec(s, end, r->dec, &r->col[j][r->nrow]);
			if (q && (q == end || *q == ' ' || *q == '\t' || *q == '\r')) {
				fe = q;
			} else {
				fe = s;
				while (fe < end && *fe != ' ' && *fe != '\t' && *fe != '\r')
					fe++;
				r->field = f;
				data_field((void *)s, (size_t)(fe - s), r);
				return r->status;
			}
		} else {
			fe = s;
			while (fe < end && *fe != ' ' && *fe != '\t' && *fe != '\r')
				fe++;
		}
		f++;
		s = fe;
	}
	r->field = f;
	data_row('\n', r);
	return r->status;
}

/* Splits a blank-separated header or units line into list, joining a
 * bracketed unit ("Fy [N]") to the name before it. */
static int split_blank_text(struct reader *r, const char *s, size_t len, struct strlist *list)
{
	const char *end = s + len, *tok;
	while ((tok = blank_token(&s, end))) {
		size_t b = (size_t)(s - tok);
		if (list->n > 0 && (*tok == '[' || *tok == '(')) {
			char *prev = list->v[list->n - 1];
			size_t a = strlen(prev);
			char *j = realloc(prev, a + b + 2);
			if (!j)
				return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
			j[a] = ' ';
			memcpy(j + a + 1, tok, b);
			j[a + b + 1] = '\0';
			list->v[list->n - 1] = j;
		} else if (strlist_add(list, dup_field(tok, b)) != PMM_OK) {
			return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
		}
	}
	return PMM_OK;
}

/* The offset of the first byte of s[0..len) that is not valid UTF-8, or -1. */
static long utf8_invalid(const unsigned char *s, size_t len)
{
	size_t i = 0;
	while (i < len) {
		unsigned c = s[i];
		if (c < 0x80) {
			i++;
			continue;
		}
		size_t n = (c >= 0xC2 && c <= 0xDF) ? 1 : (c & 0xF0) == 0xE0 ? 2
			 : (c >= 0xF0 && c <= 0xF4) ? 3 : 0;
		if (n == 0)
			return (long)i;
		for (size_t k = 1; k <= n; k++)
			if (i + k >= len || (s[i + k] & 0xC0) != 0x80)
				return (long)i;
		i += n + 1;
	}
	return -1;
}

/* s[0..len) read as Latin-1 (ISO 8859-1), as a new UTF-8 string. */
static char *latin1_to_utf8(const char *s, size_t len)
{
	char *d = malloc(2 * len + 1), *o = d;
	if (!d)
		return NULL;
	for (size_t i = 0; i < len; i++) {
		unsigned char c = (unsigned char)s[i];
		if (c < 0x80) {
			*o++ = (char)c;
		} else {
			*o++ = (char)(0xC0 | (c >> 6));
			*o++ = (char)(0x80 | (c & 0x3F));
		}
	}
	*o = '\0';
	return d;
}

/* The header or units line split into list, by the reader's separator. */
static int split_text_line(struct reader *r, struct csv_parser *p, const char *s, size_t len,
			   struct strlist *list, const char *what)
{
	if (r->blank_sep)
		return split_blank_text(r, s, len, list);
	r->target = list;
	if (csv_parse(p, s, len, header_field, header_row, r) != len)
		return csv_failed(r, p);
	/* an unterminated quote makes csv_fini fail without ending the
	 * row: the next line would otherwise be read as more header */
	if (csv_fini(p, header_field, header_row, r) != 0)
		return fail(r, PMM_EPARSE, 0, "unterminated quoted field in the %s row%s", what, "");
	return r->status;
}

/* Checks that a header or units line is UTF-8, or converts it from
 * Latin-1 when the format says so. *conv receives the converted copy (the
 * caller frees it) or NULL when the line is used as it is. */
static int header_text(struct reader *r, const char *s, size_t len, char **conv)
{
	*conv = NULL;
	long bad = utf8_invalid((const unsigned char *)s, len);
	if (bad < 0)
		return PMM_OK;
	if (r->fmt.latin1) {
		if (!(*conv = latin1_to_utf8(s, len)))
			return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
		return PMM_OK;
	}
	char byte[8], col[24];
	snprintf(byte, sizeof byte, "\\x%02X", (unsigned char)s[bad]);
	snprintf(col, sizeof col, "%ld", bad + 1);
	return fail(r, PMM_EPARSE, bad + 1,
		    "the header is not UTF-8: byte %s at column %s (a Latin-1 export, e.g. a degree "
		    "sign?); add 'encoding = latin1' to [logs] or to the run, or save the file as UTF-8",
		    byte, col);
}

/* The header row (or, with header = none, the numbered names of the first
 * data row's fields) and the map of the requested columns. */
static int read_header(struct reader *r, struct csv_parser *p, const char *s, size_t len,
		       const char *const *names, size_t nnames, int **map)
{
	if (r->fmt.separator) {
		r->delim = r->fmt.separator;
	} else {
		r->delim = detect_delimiter(s, len);
	}
	r->blank_sep = r->delim == ' ';
	if (!r->blank_sep)
		csv_set_delim(p, (unsigned char)r->delim);
	if (r->dec == ',' && r->delim == ',')
		return fail(r, PMM_EPARSE, 0,
			    "decimal = , needs a separator other than the comma (the header reads as "
			    "comma-separated); set 'separator = semicolon' (or tab, whitespace)%s%s", "", "");
	if (r->fmt.no_header) {
		struct strlist tmp = {0};
		int st = split_text_line(r, p, s, len, &tmp, "first data");
		size_t n = tmp.n;
		strlist_free(&tmp);
		if (st != PMM_OK)
			return st;
		for (size_t f = 0; f < n; f++) {
			char nm[32];
			snprintf(nm, sizeof nm, "#%zu", f + 1);
			if (strlist_add(&r->head, strdup(nm)) != PMM_OK)
				return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
		}
		r->header_line = 0;
	} else {
		char *conv;
		if (header_text(r, s, len, &conv) != PMM_OK)
			return r->status;
		int st = split_text_line(r, p, conv ? conv : s, conv ? strlen(conv) : len, &r->head,
					 "header");
		free(conv);
		if (st != PMM_OK)
			return st;
		r->header_line = r->line;
		r->units_pending = r->fmt.units_row;
	}
	r->in_header = 0;
	r->nfield = r->head.n;
	*map = malloc((r->head.n ? r->head.n : 1) * sizeof **map);
	if (!*map)
		return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	r->map = *map;
	return build_map(r, names, nnames, *map);
}

/* The units row under the header. */
static int read_units(struct reader *r, struct csv_parser *p, const char *s, size_t len)
{
	char *conv;
	r->units_pending = 0;
	if (header_text(r, s, len, &conv) != PMM_OK)
		return r->status;
	int st = split_text_line(r, p, conv ? conv : s, conv ? strlen(conv) : len, &r->units, "units");
	free(conv);
	if (st == PMM_OK && r->units.n != r->head.n) {
		char got[32], want[32];
		snprintf(got, sizeof got, "%zu", r->units.n);
		snprintf(want, sizeof want, "%zu", r->head.n);
		return fail(r, PMM_EPARSE, 0, "units row: %s fields where the header has %s", got, want);
	}
	return st;
}

/* A line libcsv would split at its delimiters only: no quote anywhere and no
 * carriage return before the end (libcsv ends a row at a bare CR), and not
 * inside a quoted field that began on an earlier line. */
static int plain_line(const char *s, size_t len)
{
	if (len > 0 && s[len - 1] == '\r')
		len--;
	return !memchr(s, '"', len) && !memchr(s, '\r', len);
}

/* The fast path for plain lines: the same fields, trimming and callbacks as
 * libcsv would give, without its byte-at-a-time state machine (which alone
 * runs at about the ingest goal; see bench/bench_ingest.c). */
static int split_plain(struct reader *r, const char *s, size_t len)
{
	if (len > 0 && s[len - 1] == '\r')
		len--;
	const char *end = s + len;
	const char delim = r->delim;
	size_t f = 0;
	for (;; f++) {
		int j = f < r->nfield ? r->map[f] : -1;
		const char *fe;
		if (j >= 0) {
			/* parse in place: the number's end is normally the delimiter */
			const char *p = (s < end && *s != ' ' && *s != '\t')
						? pmm_number_scan_dec(s, end, r->dec, &r->col[j][r->nrow])
						: NULL;
			if (!p || (p < end && *p != delim)) {
				const char *d = memchr(s, delim, (size_t)(end - s));
				fe = d ? d : end;
				if (pmm_number_parse_dec(s, (size_t)(fe - s), r->dec, &r->col[j][r->nrow]) != 0) {
					r->field = f;  /* the general path words the message */
					data_field((void *)s, (size_t)(fe - s), r);
					return r->status;
				}
			} else {
				fe = p;
			}
		} else {
			const char *d = memchr(s, delim, (size_t)(end - s));
			fe = d ? d : end;
		}
		if (fe == end)
			break;
		s = fe + 1;
	}
	r->field = f + 1;
	data_row('\n', r);
	return r->status;
}

/* Processes one complete physical line (without its '\n'). */
static int process_line(struct reader *r, struct csv_parser *p, const char *s, size_t len,
			const char *const *names, size_t nnames, int **map)
{
	r->line++;
	if (r->line == 1 && len >= 3 && !memcmp(s, "\xEF\xBB\xBF", 3)) {
		r->bom = 1;  /* Excel's "CSV UTF-8" */
		s += 3;
		len -= 3;
	}
	if (r->line <= r->fmt.skip_lines)
		return PMM_OK;
	if (len > 0 && s[0] == '#')
		return PMM_OK;
	if (is_blank_line(s, len))
		return PMM_OK;
	/* a header line with a carriage return before its end: libcsv would
	 * end the header there and take the rest as rows of the header line */
	const char *cr = r->in_header ? memchr(s, '\r', len) : NULL;
	if (cr && cr < s + len - 1) {
		char at[32];
		snprintf(at, sizeof at, "%zu", (size_t)(cr - s) + 1);
		return fail(r, PMM_EPARSE, 0,
			    "carriage return inside the header line (byte %s): the file has classic Mac "
			    "(CR-only) line endings; save it with LF or CRLF line endings%s", at, "");
	}
	if (r->in_header) {
		if (read_header(r, p, s, len, names, nnames, map) != PMM_OK || !r->fmt.no_header)
			return r->status;
		/* header = none: this line is the first data row */
	} else if (r->units_pending) {
		return read_units(r, p, s, len);
	}
	if (!r->data_line)
		r->data_line = r->line;
	if (!r->col)
		return PMM_OK;  /* the header only */
	if (r->nrow == r->cap && grow(r, len) != PMM_OK)
		return r->status;
	if (r->blank_sep)
		return split_blank(r, s, len);
	if (r->field == 0 && plain_line(s, len))
		return split_plain(r, s, len);
	if (csv_parse(p, s, len, data_field, data_row, r) != len)
		return csv_failed(r, p);
	if (csv_parse(p, "\n", 1, data_field, data_row, r) != 1)
		return csv_failed(r, p);
	return r->status;
}

static void reader_free(struct reader *r)
{
	strlist_free(&r->head);
	strlist_free(&r->units);
	for (size_t j = 0; j < r->ncol; j++)
		free(r->col[j]);
	free(r->col);
	free(r->lines);
}

/* The bounds every read path checks before a line is processed: its length,
 * and while the header row has not ended, the bytes read so far. */
static int check_bounds(struct reader *r, size_t len)
{
	int st = pmm_text_line_check(&r->lim, r->path, r->line + 1, len, r->err);
	if (st == PMM_OK && r->in_header) {
		r->header_bytes += len + 1;
		st = pmm_text_header_check(&r->lim, r->path, r->line + 1, r->header_bytes, r->err);
	}
	if (st != PMM_OK)
		r->status = st;
	return st;
}

static int read_file(struct reader *r, FILE *fp, const char *const *names, size_t nnames,
		     int header_only)
{
	struct csv_parser p;
	if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI) != 0)
		return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	int *map = NULL;
	/* A file smaller than the block gets a buffer of its size: a campaign
	 * of small logs then costs no 1 MiB allocation (an mmap, page faults
	 * and an munmap) per file. One byte more, so that the whole file and
	 * the end of file come in two reads. */
	size_t cap = r->file_size > 0 && r->file_size < BLOCK ? r->file_size + 1 : BLOCK;
	size_t have = 0;
	char *buf = malloc(cap);
	if (!buf) {
		csv_free(&p);
		return fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	}
	int eof = 0;
	while (r->status == PMM_OK && !eof) {
		if (have == cap) {  /* a line longer than the block */
			if (pmm_text_line_check(&r->lim, r->path, r->line + 1, have, r->err) != PMM_OK) {
				r->status = PMM_EPARSE;
				break;
			}
			char *b = realloc(buf, 2 * cap);
			if (!b) {
				fail(r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
				break;
			}
			buf = b;
			cap *= 2;
		}
		size_t got = fread(buf + have, 1, cap - have, fp);
		if (got == 0) {
			if (ferror(fp)) {
				fail(r, PMM_EIO, 0, "read error: %s%s", strerror(errno), "");
				break;
			}
			eof = 1;
		}
		have += got;
		size_t start = 0;
		for (;;) {
			char *nl = memchr(buf + start, '\n', have - start);
			size_t len;
			if (nl)
				len = (size_t)(nl - (buf + start));
			else if (eof && have > start)
				len = have - start;  /* last line without '\n' */
			else
				break;
			if (check_bounds(r, len) != PMM_OK ||
			    process_line(r, &p, buf + start, len, names, nnames, &map) != PMM_OK)
				break;
			start += len + (nl ? 1 : 0);
			if (header_only && !r->in_header && !r->units_pending) {
				eof = 1;
				break;
			}
		}
		memmove(buf, buf + start, have - start);
		have -= start;
	}
	if (r->status == PMM_OK && !header_only) {
		if (csv_fini(&p, data_field, data_row, r) != 0 && r->status == PMM_OK)
			fail(r, PMM_EPARSE, 0, "unterminated quoted field at the end of the file%s%s", "", "");
	}
	csv_free(&p);
	free(buf);
	free(map);
	if (r->status == PMM_OK && r->in_header) {
		long seen = r->line;
		r->line = 0;
		if (r->fmt.skip_lines > 0 && seen <= r->fmt.skip_lines) {
			char a[32], b[32];
			snprintf(a, sizeof a, "%ld", seen);
			snprintf(b, sizeof b, "%ld", r->fmt.skip_lines);
			fail(r, PMM_EDATA, 0, "the file has %s lines, all skipped (skip_lines = %s)", a, b);
		} else {
			fail(r, PMM_EDATA, 0, "empty file: no header row%s%s", "", "");
		}
	}
	if (r->status == PMM_OK && r->units_pending)
		fail(r, PMM_EDATA, 0, "no units row after the header (units_row = yes)%s%s", "", "");
	if (r->status == PMM_OK && !header_only && r->nrow == 0)
		fail(r, PMM_EDATA, 0, "no data rows after the header%s%s", "", "");
	return r->status;
}

/* A reader for path in format fmt (NULL: the defaults), with path opened
 * through the bounded reader's checks (a regular file or a FIFO, textio.h)
 * into *fp and r->file_size its size when fstat knows it (0 otherwise).
 * Unbuffered: the reader reads in blocks of its own, so stdio's buffer would
 * only add an allocation and a copy per file, which a campaign of a few
 * hundred small logs notices. */
static int reader_open(struct reader *r, const char *path, const pmm_series_format *fmt, FILE **fp,
		       pmm_error *err)
{
	memset(r, 0, sizeof *r);
	r->path = path;
	r->in_header = 1;
	r->err = err;
	if (fmt)
		r->fmt = *fmt;
	r->dec = r->fmt.decimal == ',' ? ',' : '.';
	int st = pmm_text_limits_get(&r->lim, err);
	if (st == PMM_OK)
		st = pmm_text_open(path, &r->lim, NULL, fp, err);
	if (st != PMM_OK)
		return st;
	struct stat sb;
	if (fstat(fileno(*fp), &sb) == 0 && sb.st_size > 0)
		r->file_size = (size_t)sb.st_size;
	setvbuf(*fp, NULL, _IONBF, 0);
	return PMM_OK;
}

int pmm_series_read_fmt(const char *path, const pmm_series_format *fmt,
			const char *const *names, size_t nnames, pmm_series **out, pmm_error *err)
{
	if (!path || !out || (nnames && !names))
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	*out = NULL;
	FILE *fp;
	struct reader r;
	int st = reader_open(&r, path, fmt, &fp, err);
	if (st != PMM_OK)
		return st;
	r.ncol = nnames;
	r.col = calloc(nnames ? nnames : 1, sizeof *r.col);
	if (!r.col) {
		fclose(fp);
		return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	}
	st = read_file(&r, fp, names, nnames, 0);
	fclose(fp);
	pmm_series *s = NULL;
	if (st == PMM_OK && !(s = calloc(1, sizeof *s)))
		st = fail(&r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	if (st == PMM_OK && !(s->name = calloc(nnames ? nnames : 1, sizeof *s->name)))
		st = fail(&r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	for (size_t j = 0; st == PMM_OK && j < nnames; j++)
		if (!(s->name[j] = dup_field(names[j], strlen(names[j]))))
			st = fail(&r, PMM_ENOMEM, 0, "out of memory%s%s", "", "");
	if (st != PMM_OK) {
		if (s) {
			s->ncol = nnames;
			pmm_series_free(s);
		}
		reader_free(&r);
		return st;
	}
	s->nrow = r.nrow;
	s->ncol = nnames;
	s->col = r.col;
	s->line = r.lines;
	s->nfield = r.nfield;
	s->delimiter = r.delim;
	r.col = NULL;
	r.lines = NULL;
	r.ncol = 0;
	reader_free(&r);
	*out = s;
	return PMM_OK;
}

int pmm_series_read(const char *path, const char *const *names, size_t nnames,
		    pmm_series **out, pmm_error *err)
{
	return pmm_series_read_fmt(path, NULL, names, nnames, out, err);
}

int pmm_series_header_fmt(const char *path, const pmm_series_format *fmt,
			  pmm_series_header_info *info, pmm_error *err)
{
	if (!path || !info)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	memset(info, 0, sizeof *info);
	FILE *fp;
	struct reader r;
	int st = reader_open(&r, path, fmt, &fp, err);
	if (st != PMM_OK)
		return st;
	st = read_file(&r, fp, NULL, 0, 1);
	fclose(fp);
	if (st != PMM_OK) {
		reader_free(&r);
		return st;
	}
	info->nfield = r.head.n;
	info->name = r.head.v;
	info->unit = r.units.n ? r.units.v : NULL;
	info->line = r.header_line;
	info->data_line = r.data_line;
	info->delimiter = r.delim;
	info->bom = r.bom;
	r.head.v = NULL;
	r.head.n = 0;
	if (r.units.n)
		r.units.v = NULL, r.units.n = 0;
	reader_free(&r);
	return PMM_OK;
}

void pmm_series_header_info_free(pmm_series_header_info *info)
{
	if (!info)
		return;
	pmm_series_names_free(info->name, info->nfield);
	pmm_series_names_free(info->unit, info->unit ? info->nfield : 0);
	memset(info, 0, sizeof *info);
}

int pmm_series_header(const char *path, char ***names, size_t *nfield, pmm_error *err)
{
	if (!path || !names || !nfield)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	pmm_series_header_info info;
	int st = pmm_series_header_fmt(path, NULL, &info, err);
	if (st != PMM_OK)
		return st;
	*names = info.name;
	*nfield = info.nfield;
	return PMM_OK;
}

long pmm_series_column_number(const char *name)
{
	if (!name || name[0] != '#' || name[1] < '1' || name[1] > '9')
		return 0;
	char *end;
	long n = strtol(name + 1, &end, 10);
	return *end == '\0' && n > 0 && n < 1000000 ? n : 0;
}

int pmm_series_header_split(const char *field, char *name, size_t namesize, char *unit, size_t unitsize)
{
	size_t len = strlen(field);
	while (len > 0 && field[len - 1] == ' ')
		len--;
	const char *open = NULL;
	char close = 0;
	if (len > 0 && (field[len - 1] == ']' || field[len - 1] == ')')) {
		close = field[len - 1];
		char o = close == ']' ? '[' : '(';
		for (size_t i = len - 1; i-- > 0;)
			if (field[i] == o) {
				open = field + i;
				break;
			}
	}
	const char *u0 = NULL, *u1 = NULL, *n1 = NULL;
	if (open && open > field) {
		u0 = open + 1;
		u1 = field + len - 1;
		n1 = open;
	} else {
		const char *slash = memchr(field, '/', len);
		if (slash && slash > field && slash + 1 < field + len) {
			u0 = slash + 1;
			u1 = field + len;
			n1 = slash;
		}
	}
	if (!u0) {
		snprintf(name, namesize, "%.*s", (int)len, field);
		if (unitsize)
			unit[0] = '\0';
		return 0;
	}
	while (n1 > field && (n1[-1] == ' ' || n1[-1] == '\t'))
		n1--;
	while (u0 < u1 && *u0 == ' ')
		u0++;
	while (u1 > u0 && u1[-1] == ' ')
		u1--;
	snprintf(name, namesize, "%.*s", (int)(n1 - field), field);
	snprintf(unit, unitsize, "%.*s", (int)(u1 - u0), u0);
	return 1;
}

char *pmm_series_text_visible(const char *s, char *buf, size_t size)
{
	size_t n = 0;
	if (size == 0)
		return buf;
	buf[n++] = '\'';
	for (const unsigned char *p = (const unsigned char *)s; *p && n + 6 < size; p++) {
		if (*p == '\t') {
			buf[n++] = '\\';
			buf[n++] = 't';
		} else if (*p < 0x20 || *p >= 0x7F) {
			n += (size_t)snprintf(buf + n, size - n, "\\x%02X", *p);
		} else {
			buf[n++] = (char)*p;
		}
	}
	if (n + 1 < size)
		buf[n++] = '\'';
	buf[n] = '\0';
	return buf;
}

void pmm_series_names_free(char **names, size_t n)
{
	if (!names)
		return;
	for (size_t i = 0; i < n; i++)
		free(names[i]);
	free(names);
}

void pmm_series_free(pmm_series *s)
{
	if (!s)
		return;
	for (size_t j = 0; j < s->ncol; j++) {
		if (s->col)
			free(s->col[j]);
		if (s->name)
			free(s->name[j]);
	}
	free(s->col);
	free(s->name);
	free(s->line);
	free(s);
}
