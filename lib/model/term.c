/* The term algebra: parsing term strings (`v|v|`, `vrr`, `ddn`, `v.`, `0`)
 * into exponent vectors, printing them back canonically and in the paper's
 * notation (text, UTF-8, Markdown, LaTeX), the symmetry (parity) rule of the
 * X, Y and N equations, and the value of one term at a state. Whole models
 * are evaluated by lib/model_eval.c, which compiles terms into a flat form;
 * this file is the single definition of what a term means. */
#include <pmm/term.h>

#include "names.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- names of the factors, one table per style ---- */

static const char *const names_canon[PMM_F_COUNT] = {
	"u", "|u|", "v", "|v|", "r", "|r|", "d", "|d|", "n", "|n|",
	"u.", "v.", "r."
};
static const char *const names_text[PMM_F_COUNT] = {
	"u", "|u|", "v", "|v|", "r", "|r|", "delta", "|delta|", "eta", "|eta|",
	"u.", "v.", "r."
};
static const char *const names_utf8[PMM_F_COUNT] = {
	"u", "|u|", "v", "|v|", "r", "|r|", "\xce\xb4", "|\xce\xb4|",
	"\xce\xb7", "|\xce\xb7|", "u.", "v.", "r."
};
static const char *const names_latex[PMM_F_COUNT] = {
	"u", "|u|", "v", "|v|", "r", "|r|", "\\delta", "|\\delta|",
	"\\eta", "|\\eta|", "\\dot{u}", "\\dot{v}", "\\dot{r}"
};
static const char *const names_markdown[PMM_F_COUNT] = {
	"u", "\\lvert u\\rvert", "v", "\\lvert v\\rvert", "r",
	"\\lvert r\\rvert", "\\delta", "\\lvert\\delta\\rvert", "\\eta",
	"\\lvert\\eta\\rvert", "\\dot{u}", "\\dot{v}", "\\dot{r}"
};

static const char *const *style_names(int style)
{
	switch (style) {
	case PMM_TERM_CANON: return names_canon;
	case PMM_TERM_TEXT: return names_text;
	case PMM_TERM_UTF8: return names_utf8;
	case PMM_TERM_MARKDOWN: return names_markdown;
	case PMM_TERM_LATEX: return names_latex;
	default: return NULL;
	}
}

/* ---- parsing ---- */

/* The plain factor named by letter c, or -1. */
static int plain_factor(char c)
{
	switch (c) {
	case 'u': return PMM_F_U;
	case 'v': return PMM_F_V;
	case 'r': return PMM_F_R;
	case 'd': return PMM_F_D;
	case 'n': return PMM_F_N;
	default: return -1;
	}
}

/* The acceleration of plain factor f, or -1 (d and n have none). */
static int accel_factor(int f)
{
	switch (f) {
	case PMM_F_U: return PMM_F_UD;
	case PMM_F_V: return PMM_F_VD;
	case PMM_F_R: return PMM_F_RD;
	default: return -1;
	}
}

/* A printable rendering of character c for messages. */
static void show_char(char c, char out[8])
{
	if (c == '\0')
		snprintf(out, 8, "end");
	else if (isprint((unsigned char)c))
		snprintf(out, 8, "'%c'", c);
	else
		snprintf(out, 8, "0x%02x", (unsigned)(unsigned char)c);
}

static int parse_fail(pmm_error *err, const char *s, size_t pos,
		      const char *what)
{
	char shown[8];
	show_char(s[pos], shown);
	return pmm_error_set(err, PMM_EPARSE, NULL, 0, (long)pos + 1,
			     "term \"%s\", character %zu: found %s, expected %s",
			     s, pos + 1, shown, what);
}

static const char expect_factor[] =
	"a factor: u v r d n, |u| |v| |r| |d| |n|, u. v. r. (or 0 alone)";

/* Reads one factor starting at s[*pos], advancing *pos. Returns the factor
 * or a negative status after filling err. */
static int parse_factor(const char *s, size_t *pos, pmm_error *err)
{
	size_t i = *pos;
	if (s[i] == '|') {
		int f = plain_factor(s[i + 1]);
		if (f < 0)
			return parse_fail(err, s, i + 1,
					  "u, v, r, d or n after '|'");
		if (s[i + 2] != '|')
			return parse_fail(err, s, i + 2,
					  "'|' closing the absolute value");
		*pos = i + 3;
		return f + 1; /* the absolute value follows its variable */
	}
	int f = plain_factor(s[i]);
	if (f < 0)
		return parse_fail(err, s, i,
				  s[i] == '0' ? "no 0 inside a product (0 is the constant term, alone)"
					      : expect_factor);
	if (s[i + 1] == '.') {
		int a = accel_factor(f);
		if (a < 0)
			return parse_fail(err, s, i + 1,
					  "a factor ('.' follows only u, v or r: d and n have no acceleration term)");
		*pos = i + 2;
		return a;
	}
	*pos = i + 1;
	return f;
}

int pmm_term_parse(const char *s, pmm_term *t, pmm_error *err)
{
	if (!s || !t)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "pmm_term_parse: NULL argument");
	*t = pmm_term_constant();
	if (s[0] == '\0')
		return parse_fail(err, s, 0, expect_factor);
	if (s[0] == '0') {
		if (s[1] != '\0')
			return parse_fail(err, s, 1,
					  "the end of the term (0, the constant, stands alone)");
		return PMM_OK;
	}
	pmm_term acc = pmm_term_constant();
	int degree = 0;
	size_t pos = 0;
	while (s[pos] != '\0') {
		size_t start = pos;
		int f = parse_factor(s, &pos, err);
		if (f < 0)
			return f;
		if (degree == PMM_TERM_MAX_DEGREE)
			return parse_fail(err, s, start,
					  "the end of the term (degree above 8)");
		acc.e[f]++;
		degree++;
	}
	*t = acc;
	return PMM_OK;
}

/* ---- printing ---- */

/* A bounded string builder: remembers overflow instead of failing at once. */
typedef struct sbuf {
	char *p;
	size_t size, len;
	int overflow;
} sbuf;

static void sb_put(sbuf *b, const char *s)
{
	size_t n = strlen(s);
	if (b->len + n >= b->size) {
		size_t room = b->size - b->len - 1;
		memcpy(b->p + b->len, s, room);
		b->len += room;
		b->p[b->len] = '\0';
		b->overflow = 1;
		return;
	}
	memcpy(b->p + b->len, s, n + 1);
	b->len += n;
}

/* Length of the run of ASCII letters that ends s / starts s. */
static size_t tail_letters(const char *s, size_t len)
{
	size_t k = 0;
	while (k < len && isalpha((unsigned char)s[len - 1 - k]))
		k++;
	return k;
}

static size_t head_letters(const char *s)
{
	size_t k = 0;
	while (isalpha((unsigned char)s[k]))
		k++;
	return k;
}

/* Two factor names need a space between them when letters meet and one
 * side is a word (delta, eta) or a LaTeX command (\rvert, \delta):
 * `vrr` stays tight, `v eta` and `\rvert r` do not run together. */
static int needs_space(const char *left, size_t left_len, const char *right)
{
	size_t a = tail_letters(left, left_len), b = head_letters(right);
	return a > 0 && b > 0 && (a > 1 || b > 1);
}

/* Appends the product of t's factors (or "0") in the given name table. */
static void put_body(sbuf *b, const pmm_term *t, const char *const *names)
{
	const char *prev = NULL;
	for (int f = 0; f < PMM_F_COUNT; f++) {
		for (int k = 0; k < t->e[f]; k++) {
			if (prev && needs_space(prev, strlen(prev), names[f]))
				sb_put(b, " ");
			sb_put(b, names[f]);
			prev = names[f];
		}
	}
	if (!prev)
		sb_put(b, "0");
}

static const char *eq_letter(int eq)
{
	static const char *const letters[PMM_EQ_COUNT] = { "X'", "Y'", "N'" };
	return eq >= 0 && eq < PMM_EQ_COUNT ? letters[eq] : "";
}

int pmm_term_format(const pmm_term *t, int eq, int style, char *buf,
		    size_t size)
{
	const char *const *names = style_names(style);
	if (!t || !buf || size == 0 || !names || eq < PMM_EQ_NONE ||
	    eq >= PMM_EQ_COUNT)
		return PMM_EINVAL;
	sbuf b = { buf, size, 0, 0 };
	buf[0] = '\0';
	int math = style == PMM_TERM_MARKDOWN || style == PMM_TERM_LATEX;
	int prefix = style != PMM_TERM_CANON && eq != PMM_EQ_NONE;
	if (style == PMM_TERM_MARKDOWN)
		sb_put(&b, "$");
	if (prefix) {
		sb_put(&b, eq_letter(eq));
		if (math)
			sb_put(&b, "_{");
	}
	put_body(&b, t, names);
	if (prefix && math)
		sb_put(&b, "}");
	if (style == PMM_TERM_MARKDOWN)
		sb_put(&b, "$");
	return b.overflow ? PMM_ERANGE : PMM_OK;
}

int pmm_term_string(const pmm_term *t, char *buf, size_t size)
{
	return pmm_term_format(t, PMM_EQ_NONE, PMM_TERM_CANON, buf, size);
}

/* ---- algebra ---- */

pmm_term pmm_term_constant(void)
{
	pmm_term t;
	memset(&t, 0, sizeof t);
	return t;
}

int pmm_term_degree(const pmm_term *t)
{
	int d = 0;
	for (int f = 0; f < PMM_F_COUNT; f++)
		d += t->e[f];
	return d;
}

int pmm_term_equal(const pmm_term *a, const pmm_term *b)
{
	return memcmp(a->e, b->e, sizeof a->e) == 0;
}

int pmm_term_compare(const pmm_term *a, const pmm_term *b)
{
	int da = pmm_term_degree(a), db = pmm_term_degree(b);
	if (da != db)
		return da < db ? -1 : 1;
	/* Higher exponents of earlier factors sort first: vv before vr. */
	for (int f = 0; f < PMM_F_COUNT; f++)
		if (a->e[f] != b->e[f])
			return a->e[f] > b->e[f] ? -1 : 1;
	return 0;
}

int pmm_term_mul(const pmm_term *a, const pmm_term *b, pmm_term *out)
{
	if (pmm_term_degree(a) + pmm_term_degree(b) > PMM_TERM_MAX_DEGREE)
		return PMM_ERANGE;
	pmm_term p;
	for (int f = 0; f < PMM_F_COUNT; f++)
		p.e[f] = (unsigned char)(a->e[f] + b->e[f]);
	*out = p;
	return PMM_OK;
}

int pmm_term_parity(const pmm_term *t)
{
	int odd = t->e[PMM_F_V] + t->e[PMM_F_R] + t->e[PMM_F_D] +
		  t->e[PMM_F_VD] + t->e[PMM_F_RD];
	return odd % 2 ? -1 : 1;
}

int pmm_term_is_asymmetry(const pmm_term *t)
{
	for (int f = 0; f < PMM_F_COUNT; f++)
		if (f != PMM_F_N && f != PMM_F_AN && t->e[f] != 0)
			return 0;
	return 1;
}

int pmm_term_admissible(const pmm_term *t, int eq)
{
	switch (eq) {
	case PMM_EQ_X:
		return pmm_term_parity(t) == 1;
	case PMM_EQ_Y:
	case PMM_EQ_N:
		return pmm_term_parity(t) == -1 || pmm_term_is_asymmetry(t);
	default:
		return 0;
	}
}

int pmm_term_accel_degree(const pmm_term *t)
{
	return t->e[PMM_F_UD] + t->e[PMM_F_VD] + t->e[PMM_F_RD];
}

/* ---- values ---- */

void pmm_term_state_factors(const pmm_state *s, double x[PMM_F_COUNT])
{
	x[PMM_F_U] = s->u;
	x[PMM_F_AU] = fabs(s->u);
	x[PMM_F_V] = s->v;
	x[PMM_F_AV] = fabs(s->v);
	x[PMM_F_R] = s->r;
	x[PMM_F_AR] = fabs(s->r);
	x[PMM_F_D] = s->d;
	x[PMM_F_AD] = fabs(s->d);
	x[PMM_F_N] = s->n;
	x[PMM_F_AN] = fabs(s->n);
	x[PMM_F_UD] = s->ud;
	x[PMM_F_VD] = s->vd;
	x[PMM_F_RD] = s->rd;
}

double pmm_term_value(const pmm_term *t, const pmm_state *s)
{
	double x[PMM_F_COUNT];
	pmm_term_state_factors(s, x);
	double p = 1.0;
	for (int f = 0; f < PMM_F_COUNT; f++)
		for (int k = 0; k < t->e[f]; k++)
			p *= x[f];
	return p;
}

/* The equations' names, in the order of enum pmm_equation. */
static const char *const eq_names[PMM_EQ_COUNT] = {[PMM_EQ_X] = "X", [PMM_EQ_Y] = "Y", [PMM_EQ_N] = "N"};

PMM_NAME_PAIR(pmm_term_eq_parse, pmm_term_eq_name, eq_names, PMM_EQ_COUNT)
