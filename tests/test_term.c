/* Tests of the term algebra (lib/term.c): the notation of design.md ("Term
 * notation") and equation (5) of the Esso Osaka paper: parse/print round
 * trips, the paper's notation in text, Markdown and LaTeX, the parity rule
 * (X even, Y and N odd in v, r, delta), values at a state, and bad strings
 * reported at the right character. */
#include "check.h"

#include <pmm/term.h>

#include <string.h>

static pmm_term parse_ok(const char *s)
{
	pmm_term t;
	pmm_error err = {0};
	int st = pmm_term_parse(s, &t, &err);
	CHECK(st == PMM_OK, "parse \"%s\": %s", s, err.text);
	return t;
}

static void check_round_trip(const char *canonical)
{
	pmm_term t = parse_ok(canonical);
	char buf[PMM_TERM_TEXT_MAX];
	CHECK(pmm_term_string(&t, buf, sizeof buf) == PMM_OK, "print %s",
	      canonical);
	CHECK(strcmp(buf, canonical) == 0, "\"%s\" printed back as \"%s\"",
	      canonical, buf);
}

/* Every term of equation (5), and some of the candidate terms of Table 2. */
static void test_round_trips(void)
{
	static const char *const terms[] = {
		"0", "n", "nn", "v", "r", "d", "vv", "rr", "dd", "vr", "vvn",
		"ddn", "vn", "dn", "v|v|", "r|r|", "d|d|", "ddd", "vvr", "vrr",
		"vvv", "rrr", "v|v|n", "vnn", "u.", "v.", "r.", "u", "uu",
		"u|u|", "uv", "n|n|", "|v|", "|v|r", "v|r|", "vr|r|", "vv.",
		"uvrdn", "vvvvvvvv", "u.v.r.", "|u||v||r||d||n|"
	};
	for (size_t i = 0; i < sizeof terms / sizeof terms[0]; i++)
		check_round_trip(terms[i]);
}

static void check_canonical(const char *in, const char *want)
{
	pmm_term t = parse_ok(in);
	char buf[PMM_TERM_TEXT_MAX];
	pmm_term_string(&t, buf, sizeof buf);
	CHECK(strcmp(buf, want) == 0, "\"%s\" -> \"%s\", want \"%s\"", in,
	      buf, want);
}

/* Factors may come in any order; printing puts them in canonical order. */
static void test_reordering(void)
{
	check_canonical("rvv", "vvr");
	check_canonical("rrv", "vrr");
	check_canonical("|v|v", "v|v|");
	check_canonical("ndd", "ddn");
	check_canonical("nd", "dn");
	check_canonical("nv|v|", "v|v|n");
	check_canonical("v.r", "rv.");
	check_canonical("r.v.u.", "u.v.r.");
	check_canonical("vrvr", "vvrr");
}

static void check_format(const char *term, int eq, int style,
			 const char *want)
{
	pmm_term t = parse_ok(term);
	char buf[PMM_TERM_TEXT_MAX];
	int st = pmm_term_format(&t, eq, style, buf, sizeof buf);
	CHECK(st == PMM_OK && strcmp(buf, want) == 0,
	      "format %s style %d: \"%s\", want \"%s\"", term, style, buf, want);
}

/* The paper's notation: Y'v|v|, N'delta eta, X'delta delta eta ... */
static void test_paper_notation(void)
{
	check_format("v|v|", PMM_EQ_Y, PMM_TERM_TEXT, "Y'v|v|");
	check_format("dn", PMM_EQ_N, PMM_TERM_TEXT, "N'delta eta");
	check_format("ddn", PMM_EQ_X, PMM_TERM_TEXT, "X'delta delta eta");
	check_format("d|d|", PMM_EQ_Y, PMM_TERM_TEXT, "Y'delta|delta|");
	check_format("vn", PMM_EQ_Y, PMM_TERM_TEXT, "Y'v eta");
	check_format("nn", PMM_EQ_X, PMM_TERM_TEXT, "X'eta eta");
	check_format("vrr", PMM_EQ_N, PMM_TERM_TEXT, "N'vrr");
	check_format("0", PMM_EQ_X, PMM_TERM_TEXT, "X'0");
	check_format("u.", PMM_EQ_X, PMM_TERM_TEXT, "X'u.");
	check_format("v|v|n", PMM_EQ_N, PMM_TERM_TEXT, "N'v|v|eta");
	check_format("dn", PMM_EQ_NONE, PMM_TERM_TEXT, "delta eta");
	check_format("dn", PMM_EQ_Y, PMM_TERM_CANON, "dn");

	check_format("dn", PMM_EQ_N, PMM_TERM_UTF8, "N'\xce\xb4\xce\xb7");
	check_format("d|d|", PMM_EQ_Y, PMM_TERM_UTF8,
		     "Y'\xce\xb4|\xce\xb4|");

	check_format("v|v|", PMM_EQ_Y, PMM_TERM_LATEX, "Y'_{v|v|}");
	check_format("dn", PMM_EQ_N, PMM_TERM_LATEX, "N'_{\\delta\\eta}");
	check_format("v.", PMM_EQ_Y, PMM_TERM_LATEX, "Y'_{\\dot{v}}");
	check_format("0", PMM_EQ_X, PMM_TERM_LATEX, "X'_{0}");
	check_format("ddn", PMM_EQ_X, PMM_TERM_LATEX,
		     "X'_{\\delta\\delta\\eta}");

	check_format("v|v|", PMM_EQ_Y, PMM_TERM_MARKDOWN,
		     "$Y'_{v\\lvert v\\rvert}$");
	check_format("|v|r", PMM_EQ_N, PMM_TERM_MARKDOWN,
		     "$N'_{\\lvert v\\rvert r}$");
	check_format("d|d|", PMM_EQ_Y, PMM_TERM_MARKDOWN,
		     "$Y'_{\\delta\\lvert\\delta\\rvert}$");
	check_format("vr", PMM_EQ_NONE, PMM_TERM_MARKDOWN, "$vr$");
}

static void test_format_errors(void)
{
	pmm_term t = parse_ok("vvr");
	char small[3];
	CHECK(pmm_term_string(&t, small, sizeof small) == PMM_ERANGE,
	      "short buffer");
	CHECK(strcmp(small, "vv") == 0, "truncated to \"%s\"", small);
	char buf[PMM_TERM_TEXT_MAX];
	CHECK(pmm_term_format(&t, PMM_EQ_X, 99, buf, sizeof buf) == PMM_EINVAL,
	      "bad style");
	CHECK(pmm_term_format(&t, 7, PMM_TERM_TEXT, buf, sizeof buf) ==
		      PMM_EINVAL, "bad equation");
	/* The longest term fits PMM_TERM_TEXT_MAX in the widest style. */
	pmm_term big = parse_ok("|n||n||n||n||d||d||d||d|");
	CHECK(pmm_term_format(&big, PMM_EQ_N, PMM_TERM_MARKDOWN, buf,
			      sizeof buf) == PMM_OK, "widest term fits");
}

/* Parity under (v, r, d) -> (-v, -r, -d), and the admissibility rule. */
static void test_parity(void)
{
	static const struct {
		const char *term;
		int parity, x, y;
	} cases[] = {
		{ "0", 1, 1, 1 },     { "n", 1, 1, 1 },    { "nn", 1, 1, 1 },
		{ "n|n|", 1, 1, 1 },  { "v", -1, 0, 1 },   { "r", -1, 0, 1 },
		{ "d", -1, 0, 1 },    { "vv", 1, 1, 0 },   { "vr", 1, 1, 0 },
		{ "rr", 1, 1, 0 },    { "dd", 1, 1, 0 },   { "ddn", 1, 1, 0 },
		{ "vvn", 1, 1, 0 },   { "v|v|", -1, 0, 1 }, { "|v|", 1, 1, 0 },
		{ "r|r|", -1, 0, 1 }, { "d|d|", -1, 0, 1 }, { "ddd", -1, 0, 1 },
		{ "vvr", -1, 0, 1 },  { "vrr", -1, 0, 1 }, { "dn", -1, 0, 1 },
		{ "vn", -1, 0, 1 },   { "u.", 1, 1, 0 },   { "v.", -1, 0, 1 },
		{ "r.", -1, 0, 1 },   { "u", 1, 1, 0 },    { "uv", -1, 0, 1 },
		{ "un", 1, 1, 0 },    { "v|r|", -1, 0, 1 },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		pmm_term t = parse_ok(cases[i].term);
		CHECK(pmm_term_parity(&t) == cases[i].parity, "parity %s",
		      cases[i].term);
		CHECK(pmm_term_admissible(&t, PMM_EQ_X) == cases[i].x,
		      "X admits %s", cases[i].term);
		CHECK(pmm_term_admissible(&t, PMM_EQ_Y) == cases[i].y,
		      "Y admits %s", cases[i].term);
		CHECK(pmm_term_admissible(&t, PMM_EQ_N) == cases[i].y,
		      "N admits %s", cases[i].term);
	}
	pmm_term v = parse_ok("v");
	CHECK(!pmm_term_admissible(&v, PMM_EQ_NONE), "no equation");
	pmm_term un = parse_ok("un");
	CHECK(!pmm_term_is_asymmetry(&un), "un is not a pure-eta term");
}

/* A term's value is the same sign-flipped product the parity promises. */
static void test_parity_by_value(void)
{
	static const char *const terms[] = { "v|v|", "vvr", "dn", "ddn",
					     "r.", "u.", "v|r|n", "0" };
	pmm_state s = { 0.03, 0.12, -0.31, 0.2, 1.3, 0.01, -0.02, 0.04 };
	pmm_state m = s;
	m.v = -s.v, m.r = -s.r, m.d = -s.d, m.vd = -s.vd, m.rd = -s.rd;
	for (size_t i = 0; i < sizeof terms / sizeof terms[0]; i++) {
		pmm_term t = parse_ok(terms[i]);
		double a = pmm_term_value(&t, &s), b = pmm_term_value(&t, &m);
		CHECK(a == pmm_term_parity(&t) * b, "%s: %g vs %g", terms[i],
		      a, b);
	}
}

/* Values against hand-computed products. */
static void test_values(void)
{
	pmm_state s = { 0.5, 0.1, -0.2, 0.3, 1.5, 0.7, -0.4, 0.25 };
	static const struct {
		const char *term;
		double want;
	} cases[] = {
		{ "0", 1.0 },
		{ "v", 0.1 },
		{ "v|v|", 0.1 * 0.1 },
		{ "r|r|", -0.2 * 0.2 },
		{ "vrr", 0.1 * 0.04 },
		{ "vvr", 0.01 * -0.2 },
		{ "ddn", 0.09 * 1.5 },
		{ "dn", 0.3 * 1.5 },
		{ "nn", 2.25 },
		{ "d|d|", 0.09 },
		{ "ddd", 0.027 },
		{ "u.", 0.7 },
		{ "v.", -0.4 },
		{ "r.", 0.25 },
		{ "u|u|", 0.25 },
		{ "|r|", 0.2 },
		{ "v|v|n", 0.01 * 1.5 },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		pmm_term t = parse_ok(cases[i].term);
		CHECK_REL(pmm_term_value(&t, &s), cases[i].want, 1e-15);
	}
}

static void check_bad(const char *s, long column, const char *fragment)
{
	pmm_term t;
	pmm_error err = {0};
	pmm_error_clear(&err);
	int st = pmm_term_parse(s, &t, &err);
	CHECK(st == PMM_EPARSE, "\"%s\" gave %d", s, st);
	CHECK(err.code == PMM_EPARSE, "\"%s\": code %d", s, err.code);
	CHECK(err.column == column, "\"%s\": column %ld, want %ld (%s)", s,
	      err.column, column, err.text);
	CHECK(strstr(err.text, fragment) != NULL, "\"%s\": text \"%s\" lacks \"%s\"",
	      s, err.text, fragment);
	CHECK(pmm_term_degree(&t) == 0, "\"%s\": result reset", s);
}

/* Bad strings: the column is the character that broke the grammar. */
static void test_bad_strings(void)
{
	check_bad("", 1, "expected a factor");
	check_bad("x", 1, "expected a factor");
	check_bad("vx", 2, "found 'x'");
	check_bad("V", 1, "found 'V'");
	check_bad("v|v", 4, "'|' closing");
	check_bad("v|x|", 3, "after '|'");
	check_bad("|", 2, "found end");
	check_bad("d.", 2, "no acceleration");
	check_bad("n.", 2, "no acceleration");
	check_bad("v0", 2, "constant");
	check_bad("0v", 2, "stands alone");
	check_bad("00", 2, "stands alone");
	check_bad("v v", 2, "found ' '");
	check_bad("v.|", 4, "after '|'");
	check_bad("vvvvvvvvv", 9, "degree");
	check_bad("v\tr", 2, "0x09");
	pmm_term t;
	CHECK(pmm_term_parse(NULL, &t, NULL) == PMM_EINVAL, "NULL string");
	CHECK(pmm_term_parse("v", NULL, NULL) == PMM_EINVAL, "NULL term");
	CHECK(pmm_term_parse("x", &t, NULL) == PMM_EPARSE, "NULL err");
}

static void test_algebra(void)
{
	pmm_term v = parse_ok("v"), rr = parse_ok("rr"), p;
	CHECK(pmm_term_mul(&v, &rr, &p) == PMM_OK, "mul");
	pmm_term vrr = parse_ok("vrr");
	CHECK(pmm_term_equal(&p, &vrr), "v * rr = vrr");
	pmm_term big = parse_ok("vvvvvvv");
	CHECK(pmm_term_mul(&big, &rr, &p) == PMM_ERANGE, "degree overflow");
	CHECK(pmm_term_degree(&vrr) == 3, "degree of vrr");
	pmm_term c = pmm_term_constant(), vv = parse_ok("vv"),
		 vr = parse_ok("vr");
	CHECK(pmm_term_compare(&c, &v) < 0, "0 before v");
	CHECK(pmm_term_compare(&vv, &vr) < 0, "vv before vr");
	CHECK(pmm_term_compare(&vr, &vr) == 0, "vr = vr");
	CHECK(pmm_term_compare(&vrr, &vv) > 0, "vrr after vv");
	pmm_term acc = parse_ok("v.v.r");
	CHECK(pmm_term_accel_degree(&acc) == 2, "accel degree");
}

/* The equation names: each name parses back to its equation, and only the
 * exact letters X, Y, N are equations. */
static void test_equation_names(void)
{
	CHECK(!strcmp(pmm_term_eq_name(PMM_EQ_X), "X") && !strcmp(pmm_term_eq_name(PMM_EQ_Y), "Y") &&
		      !strcmp(pmm_term_eq_name(PMM_EQ_N), "N") && pmm_term_eq_name(PMM_EQ_COUNT) == NULL &&
		      pmm_term_eq_name(PMM_EQ_NONE) == NULL,
	      "equation names");
	for (int e = 0; e < PMM_EQ_COUNT; e++)
		CHECK(pmm_term_eq_parse(pmm_term_eq_name(e)) == e, "equation %d round trip", e);
	CHECK(pmm_term_eq_parse("x") == -1 && pmm_term_eq_parse("XY") == -1 && pmm_term_eq_parse("") == -1 &&
		      pmm_term_eq_parse(NULL) == -1 && pmm_term_eq_parse("?") == -1,
	      "not equations");
}

int main(void)
{
	static check_step *const steps[] = {test_equation_names, test_round_trips, test_reordering,
					    test_paper_notation, test_format_errors, test_parity,
					    test_parity_by_value, test_values, test_bad_strings, test_algebra};
	return check_run(CHECK_STEPS(steps));
}
