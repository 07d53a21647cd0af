/* The model file: reading and writing the CSV format of docs/model-file.md.
 *
 * One row per item, every row self-describing (record, h/T, Fn, regime,
 * name, value, std_error, t_ratio, source, note), so that a spreadsheet can
 * sort and filter it. The reader feeds libcsv one physical line at a time:
 * that gives exact line numbers (libcsv reports none and drops blank lines),
 * lets '#' comment lines through unseen, and turns a quoted field left open
 * at a line end into an error instead of a silent multi-line note. Every
 * failure names file, line, the CSV field (as column) and what was expected. */
#include <pmm/model.h>

#include "grow.h"
#include "textio.h"

#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum col_id {
	COL_RECORD, COL_HT, COL_FN, COL_REGIME, COL_NAME, COL_VALUE, COL_SE,
	COL_T, COL_SOURCE, COL_NOTE, COL_COUNT
};

static const char *const col_names[COL_COUNT] = {
	"record", "h/T", "Fn", "regime", "name", "value", "std_error",
	"t_ratio", "source", "note"
};

static const char *const source_names[] = { "", "measured", "assumed",
					    "fitted", "given" };
static const char *const mass_names[PMM_MASS_COUNT] = { "m", "Iz", "xG" };
static const char *const ship_names[PMM_SHIP_COUNT] = { "Lpp", "scale",
							"rho" };
static const char *const regime_names[] = { "ahead", "astern" };

/* ---- reader state ---- */

typedef struct reader {
	const char *path;
	pmm_error *err;
	long line;
	int status;
	/* the row being collected by the libcsv callbacks */
	char **field;
	size_t nfield, capfield;
	size_t rows_done;
	/* header: pos[id] = field index of column id */
	int have_header;
	size_t pos[COL_COUNT];
	/* the model and where its items were first seen */
	pmm_model *m;
	long *cond_line;
	size_t cap_cond_line;
	long ship_line[PMM_SHIP_COUNT];
} reader;

static int fail(reader *r, int code, int col, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

/* Records the first error; col is a column id (-1: none) or, when
 * >= COL_COUNT, a raw 1-based field number offset by COL_COUNT. */
static int fail(reader *r, int code, int col, const char *fmt, ...)
{
	if (r->status)
		return r->status;
	long column = 0;
	if (col >= COL_COUNT)
		column = col - COL_COUNT;
	else if (col >= 0)
		column = r->have_header ? (long)r->pos[col] + 1 : col + 1;
	char text[PMM_ERROR_TEXT_MAX];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(text, sizeof text, fmt, ap);
	va_end(ap);
	r->status = code;
	pmm_error_set(r->err, code, r->path, r->line, column, "%s", text);
	return code;
}

static const char *fld(const reader *r, int col)
{
	return r->field[r->pos[col]];
}

/* ---- field parsers ---- */

static int is_nonfinite_word(const char *s)
{
	if (*s == '+' || *s == '-')
		s++;
	return strncmp(s, "nan", 3) == 0 || strncmp(s, "NaN", 3) == 0 ||
	       strncmp(s, "NAN", 3) == 0 || strncmp(s, "inf", 3) == 0 ||
	       strncmp(s, "Inf", 3) == 0 || strncmp(s, "INF", 3) == 0;
}

/* Parses column col as a decimal number. An empty field gives NaN when
 * optional, an error when required. */
static int parse_number(reader *r, int col, int required, double *out)
{
	const char *s = fld(r, col);
	*out = NAN;
	if (s[0] == '\0')
		return required ? fail(r, PMM_EPARSE, col,
				       "%s: expected a number, found an empty field",
				       col_names[col])
				: PMM_OK;
	if (is_nonfinite_word(s))
		return fail(r, PMM_EDATA, col,
			    "%s: \"%s\": NaN and infinite values are not allowed",
			    col_names[col], s);
	size_t bad = strspn(s, "0123456789+-.eE");
	char *end = NULL;
	double x = s[bad] == '\0' ? strtod(s, &end) : 0.0;
	if (s[bad] != '\0' || !end || *end != '\0')
		return fail(r, PMM_EPARSE, col,
			    "%s: expected a number, found \"%s\"", col_names[col], s);
	if (!isfinite(x))
		return fail(r, PMM_EDATA, col,
			    "%s: \"%s\" overflows a double", col_names[col], s);
	*out = x;
	return PMM_OK;
}

static int parse_empty(reader *r, int col, const char *record)
{
	if (fld(r, col)[0] != '\0')
		return fail(r, PMM_EPARSE, col,
			    "%s: expected an empty field in a %s row, found \"%s\"",
			    col_names[col], record, fld(r, col));
	return PMM_OK;
}

/* Index of s in names[0..n), or -1. */
static int lookup(const char *s, const char *const *names, int n)
{
	for (int i = 0; i < n; i++)
		if (strcmp(s, names[i]) == 0)
			return i;
	return -1;
}

static int parse_source(reader *r, int *source)
{
	*source = lookup(fld(r, COL_SOURCE), source_names, 5);
	if (*source < 0)
		return fail(r, PMM_EPARSE, COL_SOURCE,
			    "source: expected measured, assumed, fitted, given or empty, found \"%s\"",
			    fld(r, COL_SOURCE));
	return PMM_OK;
}

/* ---- the condition key of a row ---- */

typedef struct key {
	double h_T, Fn;
	int regime;
} key;

static int parse_key(reader *r, key *k)
{
	int st = parse_number(r, COL_HT, 1, &k->h_T);
	if (!st && k->h_T <= 0)
		st = fail(r, PMM_EDATA, COL_HT, "h/T must be positive, found %s",
			  fld(r, COL_HT));
	if (!st)
		st = parse_number(r, COL_FN, 1, &k->Fn);
	if (!st && k->Fn < 0)
		st = fail(r, PMM_EDATA, COL_FN, "Fn must not be negative, found %s",
			  fld(r, COL_FN));
	if (st)
		return st;
	k->regime = lookup(fld(r, COL_REGIME), regime_names, 2);
	if (k->regime < 0)
		return fail(r, PMM_EPARSE, COL_REGIME,
			    "regime: expected ahead or astern, found \"%s\"",
			    fld(r, COL_REGIME));
	return PMM_OK;
}

/* The declared condition of the row's key, or an error. */
static int find_declared(reader *r, size_t *ci)
{
	key k;
	int st = parse_key(r, &k);
	if (st)
		return st;
	if (pmm_model_find(r->m, k.h_T, k.Fn, k.regime, 0.0, ci) != PMM_OK)
		return fail(r, PMM_EDATA, COL_HT,
			    "no condition row declares h/T %s, Fn %s, %s before this row",
			    fld(r, COL_HT), fld(r, COL_FN), regime_names[k.regime]);
	return PMM_OK;
}

static int no_statistics(reader *r, const char *record)
{
	int st = parse_empty(r, COL_SE, record);
	return st ? st : parse_empty(r, COL_T, record);
}

/* A record of a declared condition that carries no statistics (mass,
 * range): the condition's index, or an error. */
static int declared_plain(reader *r, const char *record, size_t *ci)
{
	int st = find_declared(r, ci);
	return st ? st : no_statistics(r, record);
}

/* The row's value and its source, which must be src_a or src_b (what: the
 * record in the message, expected: the two sources' names). */
static int value_and_source(reader *r, const char *what, int src_a, int src_b, const char *expected,
			    double *value, int *source)
{
	int st = parse_number(r, COL_VALUE, 1, value);
	if (!st)
		st = parse_source(r, source);
	if (!st && *source != src_a && *source != src_b)
		st = fail(r, PMM_EPARSE, COL_SOURCE, "source of %s: expected %s, found \"%s\"", what, expected,
			  fld(r, COL_SOURCE));
	return st;
}

/* ---- records ---- */

static int record_ship(reader *r)
{
	int st = parse_empty(r, COL_HT, "ship");
	if (!st)
		st = parse_empty(r, COL_FN, "ship");
	if (!st)
		st = parse_empty(r, COL_REGIME, "ship");
	if (!st)
		st = no_statistics(r, "ship");
	if (st)
		return st;
	int which = lookup(fld(r, COL_NAME), ship_names, PMM_SHIP_COUNT);
	if (which < 0)
		return fail(r, PMM_EPARSE, COL_NAME,
			    "ship: expected Lpp, scale or rho, found \"%s\"",
			    fld(r, COL_NAME));
	if (r->ship_line[which])
		return fail(r, PMM_EDATA, COL_NAME,
			    "ship %s given twice (first at line %ld)",
			    ship_names[which], r->ship_line[which]);
	double value;
	int source;
	st = parse_number(r, COL_VALUE, 1, &value);
	if (!st && value <= 0)
		st = fail(r, PMM_EDATA, COL_VALUE, "ship %s must be positive",
			  ship_names[which]);
	if (!st)
		st = parse_source(r, &source);
	if (st)
		return st;
	r->ship_line[which] = r->line;
	st = pmm_model_set_ship(r->m, which, value, source, fld(r, COL_NOTE),
				r->line);
	return st ? fail(r, st, -1, "cannot store ship data") : PMM_OK;
}

static int remember_condition_line(reader *r, size_t ci)
{
	if (ci >= r->cap_cond_line) {
		size_t cap = r->cap_cond_line ? 2 * r->cap_cond_line : 8;
		long *p = realloc(r->cond_line, cap * sizeof *p);
		if (!p)
			return fail(r, PMM_ENOMEM, -1, "out of memory");
		r->cond_line = p;
		r->cap_cond_line = cap;
	}
	r->cond_line[ci] = r->line;
	return PMM_OK;
}

static int record_condition(reader *r)
{
	key k;
	double U0;
	int source;
	int st = parse_key(r, &k);
	if (!st && strcmp(fld(r, COL_NAME), "U0") != 0)
		st = fail(r, PMM_EPARSE, COL_NAME,
			  "condition: expected name U0, found \"%s\"", fld(r, COL_NAME));
	if (!st)
		st = parse_number(r, COL_VALUE, 0, &U0);
	if (!st && U0 <= 0)
		st = fail(r, PMM_EDATA, COL_VALUE, "U0 must be positive");
	if (!st)
		st = no_statistics(r, "condition");
	if (!st)
		st = parse_source(r, &source);
	if (st)
		return st;
	size_t ci;
	st = pmm_model_add_condition(r->m, k.h_T, k.Fn, k.regime, &ci);
	if (st == PMM_EDATA)
		return fail(r, PMM_EDATA, COL_HT,
			    "condition h/T %s, Fn %s, %s given twice (first at line %ld)",
			    fld(r, COL_HT), fld(r, COL_FN), regime_names[k.regime],
			    r->cond_line[ci]);
	if (!st)
		st = remember_condition_line(r, ci);
	if (!st)
		st = pmm_model_set_speed(r->m, ci, U0, source, fld(r, COL_NOTE),
					 r->line);
	return st ? fail(r, st, -1, "cannot store the condition") : PMM_OK;
}

static int record_mass(reader *r)
{
	size_t ci;
	int st = declared_plain(r, "mass", &ci);
	if (st)
		return st;
	int which = lookup(fld(r, COL_NAME), mass_names, PMM_MASS_COUNT);
	if (which < 0)
		return fail(r, PMM_EPARSE, COL_NAME,
			    "mass: expected m, Iz or xG, found \"%s\"", fld(r, COL_NAME));
	const pmm_quantity *q = &pmm_model_condition(r->m, ci)->mass[which];
	if (!isnan(q->value))
		return fail(r, PMM_EDATA, COL_NAME,
			    "mass %s given twice for this condition (first at line %ld)",
			    mass_names[which], q->line);
	double value;
	int source;
	st = value_and_source(r, "a mass property", PMM_SOURCE_MEASURED, PMM_SOURCE_ASSUMED, "measured or assumed",
			      &value, &source);
	if (st)
		return st;
	st = pmm_model_set_mass(r->m, ci, which, value, source,
				fld(r, COL_NOTE), r->line);
	return st ? fail(r, st, -1, "cannot store the mass property") : PMM_OK;
}

/* A tested-range bound: name "<quantity>_min" or "<quantity>_max". */
static int record_range(reader *r)
{
	size_t ci;
	int st = declared_plain(r, "range", &ci);
	if (st)
		return st;
	const char *name = fld(r, COL_NAME);
	size_t len = strlen(name);
	int which = -1, upper = -1;
	if (len > 4 && (!strcmp(name + len - 4, "_min") || !strcmp(name + len - 4, "_max"))) {
		upper = name[len - 2] == 'a';
		for (int k = 0; k < PMM_RANGE_COUNT; k++) {
			const char *q = pmm_model_range_name(k);
			if (strlen(q) == len - 4 && !strncmp(name, q, len - 4))
				which = k;
		}
	}
	if (which < 0)
		return fail(r, PMM_EPARSE, COL_NAME,
			    "range: expected eta, v, r, delta, beta or u followed by _min or _max "
			    "(e.g. eta_min), found \"%s\"", name);
	const pmm_range *old = &pmm_model_condition(r->m, ci)->range[which];
	if (!isnan(upper ? old->hi : old->lo))
		return fail(r, PMM_EDATA, COL_NAME,
			    "range %s given twice for this condition (first at line %ld)", name, old->line);
	double value;
	int source;
	st = value_and_source(r, "a range bound", PMM_SOURCE_NONE, PMM_SOURCE_MEASURED, "measured or empty",
			      &value, &source);
	if (st)
		return st;
	st = pmm_model_set_range(r->m, ci, which, upper ? NAN : value, upper ? value : NAN, r->line);
	if (st)
		return fail(r, PMM_EDATA, COL_VALUE,
			    "range %s: %s %s the %s given at line %ld (expected %s_min <= %s_max)", name,
			    fld(r, COL_VALUE), upper ? "is below" : "is above", upper ? "minimum" : "maximum",
			    old->line, pmm_model_range_name(which), pmm_model_range_name(which));
	return PMM_OK;
}

static int record_coef(reader *r, int eq)
{
	size_t ci;
	int st = find_declared(r, &ci);
	if (st)
		return st;
	pmm_coef cf;
	pmm_error terr = {0};
	if (pmm_term_parse(fld(r, COL_NAME), &cf.term, &terr) != PMM_OK)
		return fail(r, PMM_EPARSE, COL_NAME, "%s", terr.text);
	const pmm_coef *old = pmm_model_find_coef(r->m, ci, eq, &cf.term);
	if (old)
		return fail(r, PMM_EDATA, COL_NAME,
			    "term %s given twice in %c of this condition (first at line %ld)",
			    fld(r, COL_NAME), "XYN"[eq], old->line);
	st = parse_number(r, COL_VALUE, 1, &cf.value);
	if (!st)
		st = parse_number(r, COL_SE, 0, &cf.se);
	if (!st)
		st = parse_number(r, COL_T, 0, &cf.t);
	if (!st)
		st = parse_source(r, &cf.source);
	if (st)
		return st;
	cf.note = fld(r, COL_NOTE);
	cf.line = r->line;
	st = pmm_model_set_coef(r->m, ci, eq, &cf);
	return st ? fail(r, st, -1, "cannot store the coefficient") : PMM_OK;
}

static int process_record(reader *r)
{
	const char *rec = fld(r, COL_RECORD);
	const int eq = pmm_term_eq_parse(rec); /* a coefficient of X, Y or N */
	if (eq >= 0)
		return record_coef(r, eq);
	if (strcmp(rec, "condition") == 0)
		return record_condition(r);
	if (strcmp(rec, "mass") == 0)
		return record_mass(r);
	if (strcmp(rec, "range") == 0)
		return record_range(r);
	if (strcmp(rec, "ship") == 0)
		return record_ship(r);
	return fail(r, PMM_EPARSE, COL_RECORD,
		    "record: expected ship, condition, mass, range, X, Y or N, found \"%s\"",
		    rec);
}

static int process_header(reader *r)
{
	int seen[COL_COUNT] = { 0 };
	for (size_t i = 0; i < r->nfield; i++) {
		int id = lookup(r->field[i], col_names, COL_COUNT);
		if (id < 0 || seen[id])
			return fail(r, PMM_EPARSE, COL_COUNT + (int)i + 1,
				    "header: %s column \"%s\": expected the columns record,h/T,Fn,regime,name,value,std_error,t_ratio,source,note",
				    id < 0 ? "unknown" : "repeated", r->field[i]);
		seen[id] = 1;
		r->pos[id] = i;
	}
	for (int id = 0; id < COL_COUNT; id++)
		if (!seen[id])
			return fail(r, PMM_EPARSE, -1,
				    "header: column \"%s\" missing", col_names[id]);
	r->have_header = 1;
	return PMM_OK;
}

static int process_row(reader *r)
{
	if (!r->have_header)
		return process_header(r);
	if (r->nfield != COL_COUNT)
		return fail(r, PMM_EPARSE,
			    COL_COUNT + (int)(r->nfield < COL_COUNT ? r->nfield : COL_COUNT) + 1,
			    "ragged row: %zu fields, the header has %d", r->nfield,
			    COL_COUNT);
	return process_record(r);
}

/* ---- libcsv callbacks ---- */

static void on_field(void *data, size_t len, void *ctx)
{
	reader *r = ctx;
	if (r->status)
		return;
	char **p = pmm_grow(r->field, r->nfield, &r->capfield, sizeof *p, 16);
	if (!p) {
		fail(r, PMM_ENOMEM, -1, "out of memory");
		return;
	}
	r->field = p;
	char *copy = malloc(len + 1);
	if (!copy) {
		fail(r, PMM_ENOMEM, -1, "out of memory");
		return;
	}
	memcpy(copy, data, len);
	copy[len] = '\0';
	r->field[r->nfield++] = copy;
}

static void clear_row(reader *r)
{
	for (size_t i = 0; i < r->nfield; i++)
		free(r->field[i]);
	r->nfield = 0;
}

static void on_row(int term, void *ctx)
{
	reader *r = ctx;
	r->rows_done++;
	if (!r->status)
		process_row(r);
	clear_row(r);
}

/* ---- lines ---- */

static int skip_line(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	return *s == '\0' || *s == '\n' || *s == '\r' || *s == '#';
}

static int feed_line(reader *r, struct csv_parser *p, const char *s,
		     size_t len)
{
	size_t rows = r->rows_done;
	size_t done = csv_parse(p, s, len, on_field, on_row, r);
	if (!r->status && (done < len || csv_error(p) != CSV_SUCCESS))
		return fail(r, PMM_EPARSE, COL_COUNT + (int)r->nfield + 1,
			    "malformed CSV near character %zu: %s (quotes must enclose a whole field)",
			    done + 1, csv_strerror(csv_error(p)));
	if (!r->status && s[len - 1] != '\n')
		csv_parse(p, "\n", 1, on_field, on_row, r);
	if (!r->status && r->rows_done == rows)
		return fail(r, PMM_EPARSE, COL_COUNT + (int)r->nfield + 1,
			    "quoted field not closed on this line (notes cannot span lines)");
	return r->status;
}

static int read_lines(reader *r, FILE *fp, struct csv_parser *p)
{
	char *buf = NULL;
	size_t cap = 0, total = 0;
	ssize_t n = 0;
	pmm_text_limits lim;
	if ((r->status = pmm_text_limits_get(&lim, r->err)) != PMM_OK)
		return r->status;
	while (!r->status &&
	       (n = pmm_text_getline(&buf, &cap, fp, &lim, r->path, r->line + 1, &total, r->err)) > 0) {
		r->line++;
		const char *s = buf;
		if (r->line == 1 && strncmp(s, "\xef\xbb\xbf", 3) == 0)
			s += 3, n -= 3; /* a spreadsheet's UTF-8 byte order mark */
		if (n > 0 && !skip_line(s))
			feed_line(r, p, s, (size_t)n);
	}
	free(buf);
	if (!r->status && n < 0)
		r->status = (int)n;
	return r->status;
}

static int check_complete(reader *r)
{
	if (!r->have_header)
		return fail(r, PMM_EPARSE, -1,
			    "no header row: expected record,h/T,Fn,regime,name,value,std_error,t_ratio,source,note");
	for (size_t i = 0; i < pmm_model_condition_count(r->m); i++) {
		const pmm_condition *c = pmm_model_condition(r->m, i);
		for (int k = 0; k < PMM_MASS_COUNT; k++) {
			if (!isnan(c->mass[k].value))
				continue;
			r->line = r->cond_line[i];
			return fail(r, PMM_EDATA, -1,
				    "condition h/T %g, Fn %g, %s lacks the mass property %s (a mass row, source measured or assumed)",
				    c->h_T, c->Fn, regime_names[c->regime],
				    mass_names[k]);
		}
		for (int k = 0; k < PMM_RANGE_COUNT; k++) {
			const pmm_range *g = &c->range[k];
			if (isnan(g->lo) == isnan(g->hi))
				continue;
			r->line = g->line;
			return fail(r, PMM_EDATA, -1, "range %s_%s without %s_%s in condition h/T %g, Fn %g, %s",
				    pmm_model_range_name(k), isnan(g->lo) ? "max" : "min",
				    pmm_model_range_name(k), isnan(g->lo) ? "min" : "max", c->h_T, c->Fn,
				    regime_names[c->regime]);
		}
	}
	return PMM_OK;
}

static void reader_free(reader *r)
{
	clear_row(r);
	free(r->field);
	free(r->cond_line);
}

int pmm_model_read(const char *path, pmm_model **out, pmm_error *err)
{
	if (out)
		*out = NULL;
	if (!path || !out)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0,
				     "pmm_model_read: NULL argument");
	pmm_error_clear(err);
	FILE *fp;
	int st = pmm_text_open(path, NULL, NULL, &fp, err);
	if (st != PMM_OK)
		return st;
	reader r = { .path = path, .err = err, .m = pmm_model_new() };
	struct csv_parser p;
	if (!r.m || csv_init(&p, CSV_STRICT | CSV_APPEND_NULL) != 0) {
		pmm_model_free(r.m);
		fclose(fp);
		return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	}
	read_lines(&r, fp, &p);
	/* Every line ended its row, so csv_fini has nothing left to flush. */
	csv_fini(&p, on_field, on_row, &r);
	csv_free(&p);
	fclose(fp);
	if (!r.status)
		check_complete(&r);
	reader_free(&r);
	if (r.status) {
		pmm_model_free(r.m);
		return r.status;
	}
	*out = r.m;
	return PMM_OK;
}

/* ---- writing ---- */

/* The shortest of %.15g, %.16g, %.17g that reads back as x. */
static void format_number(double x, char *buf, size_t size)
{
	if (isnan(x)) {
		buf[0] = '\0';
		return;
	}
	for (int prec = 15; prec <= 17; prec++) {
		snprintf(buf, size, "%.*g", prec, x);
		double back = strtod(buf, NULL);
		if (back == x && signbit(back) == signbit(x))
			return;
	}
}

typedef struct row_out {
	const char *record;
	const pmm_condition *cond; /* NULL for ship rows */
	const char *name;
	double value, se, t;
	int source;
	const char *note;
} row_out;

static void write_key(FILE *fp, const pmm_condition *c)
{
	char a[32], b[32];
	if (!c) {
		fputs(",,,", fp);
		return;
	}
	format_number(c->h_T, a, sizeof a);
	format_number(c->Fn, b, sizeof b);
	fprintf(fp, "%s,%s,%s,", a, b, regime_names[c->regime]);
}

static int write_row(FILE *fp, const row_out *w)
{
	char v[32], se[32], t[32];
	format_number(w->value, v, sizeof v);
	format_number(w->se, se, sizeof se);
	format_number(w->t, t, sizeof t);
	fprintf(fp, "%s,", w->record);
	write_key(fp, w->cond);
	fprintf(fp, "%s,%s,%s,%s,%s,", w->name, v, se, t,
		source_names[w->source]);
	if (w->note && w->note[0] && csv_fwrite(fp, w->note, strlen(w->note)))
		return PMM_EIO;
	return fputc('\n', fp) == EOF ? PMM_EIO : PMM_OK;
}

static int write_quantity(FILE *fp, const char *record,
			  const pmm_condition *c, const char *name,
			  const pmm_quantity *q)
{
	row_out w = { record, c, name, q->value, NAN, NAN, q->source, q->note };
	return write_row(fp, &w);
}

static int write_condition(FILE *fp, const pmm_condition *c)
{
	int st = write_quantity(fp, "condition", c, "U0", &c->speed);
	for (int k = 0; !st && k < PMM_MASS_COUNT; k++)
		if (!isnan(c->mass[k].value))
			st = write_quantity(fp, "mass", c, mass_names[k],
					    &c->mass[k]);
	static const char *const range_note[PMM_RANGE_COUNT] = {
		"tested range of the fitted data: eta (propulsion ratio)",
		"tested range of the fitted data: v' (prime)",
		"tested range of the fitted data: r' (prime)",
		"tested range of the fitted data: delta, rad",
		"tested range of the fitted data: drift angle beta = atan2(-v, u), rad",
		"tested range of the fitted data: u' = (u - U0)/U0 (surge runs)",
	};
	for (int k = 0; !st && k < PMM_RANGE_COUNT; k++) {
		if (isnan(c->range[k].lo) || isnan(c->range[k].hi))
			continue;
		char name[16];
		snprintf(name, sizeof name, "%s_min", pmm_model_range_name(k));
		row_out lo = { "range", c, name, c->range[k].lo, NAN, NAN, PMM_SOURCE_MEASURED, range_note[k] };
		st = write_row(fp, &lo);
		snprintf(name, sizeof name, "%s_max", pmm_model_range_name(k));
		row_out hi = { "range", c, name, c->range[k].hi, NAN, NAN, PMM_SOURCE_MEASURED, range_note[k] };
		if (!st)
			st = write_row(fp, &hi);
	}
	static const char *const eq_names[PMM_EQ_COUNT] = { "X", "Y", "N" };
	for (int eq = 0; !st && eq < PMM_EQ_COUNT; eq++) {
		for (size_t k = 0; !st && k < c->ncoef[eq]; k++) {
			const pmm_coef *cf = &c->coef[eq][k];
			char term[PMM_TERM_TEXT_MAX];
			pmm_term_string(&cf->term, term, sizeof term);
			row_out w = { eq_names[eq], c, term, cf->value, cf->se,
				      cf->t, cf->source, cf->note };
			st = write_row(fp, &w);
		}
	}
	return st;
}

static int write_all(FILE *fp, const pmm_model *m)
{
	/* no comment line: the file opens with its header row, as every CSV pmm
	 * writes (docs/outputs.md), so that pandas and R read it as it is */
	for (int id = 0; id < COL_COUNT; id++)
		fprintf(fp, "%s%c", col_names[id], id + 1 < COL_COUNT ? ',' : '\n');
	int st = PMM_OK;
	for (int k = 0; !st && k < PMM_SHIP_COUNT; k++) {
		const pmm_quantity *q = pmm_model_ship(m, k);
		if (!isnan(q->value))
			st = write_quantity(fp, "ship", NULL, ship_names[k], q);
	}
	for (size_t i = 0; !st && i < pmm_model_condition_count(m); i++)
		st = write_condition(fp, pmm_model_condition(m, i));
	return st;
}

int pmm_model_write(const pmm_model *m, const char *path, pmm_error *err)
{
	if (!m || !path)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0,
				     "pmm_model_write: NULL argument");
	FILE *fp = fopen(path, "w");
	if (!fp)
		return pmm_error_set(err, PMM_EIO, path, 0, 0,
				     "cannot open for writing: %s", strerror(errno));
	int st = write_all(fp, m);
	if (ferror(fp))
		st = PMM_EIO;
	if (fclose(fp) != 0)
		st = PMM_EIO;
	if (st)
		return pmm_error_set(err, st, path, 0, 0, "write failed");
	return PMM_OK;
}
