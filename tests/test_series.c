/* The time-series CSV reader and the number parser: delimiters, comments,
 * CRLF, and every malformed-file case with the line and field it must name;
 * the fast number parser against strtod (correct rounding) on random and
 * edge-case inputs. */
#include "check.h"

#include <pmm/series.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const char *const want3[] = {"time", "a", "b"};

/* Reads the n columns names of path; a failed read is a failed check (NULL). */
static pmm_series *read_ok(const char *path, const char *const *names, size_t n)
{
	pmm_series *s = NULL;
	pmm_error e = {0};
	int st = pmm_series_read(path, names, n, &s, &e);
	CHECK(st == PMM_OK, "%s: status %d: %s", path, st, e.text);
	return st == PMM_OK ? s : NULL;
}

static void read_good(void)
{
	pmm_series *s = read_ok("testdata/series/semicolon.csv", want3, 3);
	if (!s)
		return;
	CHECK(s->nrow == 3, "nrow %zu", s->nrow);
	CHECK(s->delimiter == ';', "delimiter '%c'", s->delimiter);
	CHECK_NEAR(s->col[1][1], -300.0, 0);
	CHECK_NEAR(s->col[2][2], 8.0, 0);
	CHECK(s->line[0] == 4 && s->line[1] == 6 && s->line[2] == 8,
	      "lines %u %u %u", s->line[0], s->line[1], s->line[2]);
	pmm_series_free(s);

	/* only some columns, in another order */
	static const char *const ba[] = {"b", "time"};
	s = read_ok("testdata/series/tab_crlf.csv", ba, 2);
	if (!s)
		return;
	CHECK(s->delimiter == '\t', "delimiter");
	CHECK(s->nrow == 2, "nrow %zu", s->nrow);
	CHECK_NEAR(s->col[0][1], 4.0, 0);
	CHECK_NEAR(s->col[1][1], 0.5, 0);
	pmm_series_free(s);
}

/* Lines with quotes go through libcsv, plain lines through the fast path:
 * both must give the same numbers (and libcsv's trimming of blanks). */
static void quoted_and_plain(void)
{
	pmm_series *s = read_ok("testdata/series/quoted.csv", want3, 3);
	if (!s)
		return;
	CHECK(s->nrow == 4, "nrow %zu", s->nrow);
	CHECK_NEAR(s->col[0][1], 0.1, 0);
	CHECK_NEAR(s->col[1][1], -300, 0);
	CHECK_NEAR(s->col[2][2], 8, 0);
	CHECK_NEAR(s->col[1][3], 9, 0);
	pmm_series_free(s);
}

static void read_bad(const char *file, int code, long line, long column, const char *needle)
{
	pmm_series *s = (pmm_series *)1;
	pmm_error e = {0};
	char path[256];
	snprintf(path, sizeof path, "testdata/series/%s", file);
	int st = pmm_series_read(path, want3, 3, &s, &e);
	CHECK(st == code, "%s: status %d, expected %d (%s)", file, st, code, e.text);
	CHECK(s == NULL, "%s: output not NULL on error", file);
	CHECK(e.line == line, "%s: line %ld, expected %ld", file, e.line, line);
	CHECK(e.column == column, "%s: column %ld, expected %ld", file, e.column, column);
	CHECK(strstr(e.text, needle) != NULL, "%s: message '%s' lacks '%s'", file, e.text, needle);
	CHECK(strcmp(e.file, path) == 0, "%s: file '%s'", file, e.file);
}

static void bad_files(void)
{
	read_bad("ragged.csv", PMM_EPARSE, 3, 3, "ragged row: 2 fields where the header has 3");
	read_bad("text.csv", PMM_EPARSE, 3, 2, "found 'x1'");
	read_bad("nan.csv", PMM_EPARSE, 3, 2, "found 'nan'");
	read_bad("inf.csv", PMM_EPARSE, 3, 2, "found 'inf'");
	read_bad("emptyfield.csv", PMM_EPARSE, 3, 2, "empty field in column 'a'");
	read_bad("empty.csv", PMM_EDATA, 0, 0, "empty file");
	read_bad("comments_only.csv", PMM_EDATA, 0, 0, "empty file");
	read_bad("dupcol.csv", PMM_EDATA, 1, 3, "column 'a' appears twice");
	read_bad("header_only.csv", PMM_EDATA, 1, 0, "no data rows");
	read_bad("unterminated.csv", PMM_EPARSE, 2, 0, "unterminated quoted field");
	read_bad("does-not-exist.csv", PMM_EIO, 0, 0, "cannot open");
	static const char *const missing[] = {"time", "c"};
	pmm_series *s;
	pmm_error e = {0};
	int st = pmm_series_read("testdata/series/semicolon.csv", missing, 2, &s, &e);
	CHECK(st == PMM_ENOTFOUND && strstr(e.text, "no column 'c'"), "missing column: %d %s", st, e.text);
}

static uint64_t rng = 88172645463325252ull;
static uint64_t next(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return rng;
}

static void number_parser(void)
{
	static const char *good[] = {"0", "-0", "1", "+1", "0.5", ".5", "5.", "1e5", "1E-5", "-2.5e+3",
				     "123456789012345678901234567890", "0.000000000000000000000123",
				     "1.7976931348623157e308", "4.9e-324", "2.2250738585072014e-308",
				     "9007199254740993", "0.1", "  3.25 ", "1e-400"};
	for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
		double v, ref = strtod(good[i], NULL);
		int st = pmm_number_parse(good[i], strlen(good[i]), &v);
		CHECK(st == 0 && memcmp(&v, &ref, sizeof v) == 0, "'%s' -> %.17g (st %d), strtod %.17g",
		      good[i], v, st, ref);
	}
	static const char *bad[] = {"", " ", "-", ".", "e5", "1e", "1e+", "nan", "NaN", "inf", "-inf",
				    "0x10", "1,5", "1.2.3", "1e400", "12a", "--1"};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		double v;
		CHECK(pmm_number_parse(bad[i], strlen(bad[i]), &v) == -1, "'%s' accepted", bad[i]);
	}
	/* random numbers printed with a few formats must parse to strtod's value */
	int mismatches = 0;
	for (int i = 0; i < 200000; i++) {
		uint64_t bits = next();
		double x;
		memcpy(&x, &bits, sizeof x);
		if (!isfinite(x))
			continue;
		if (i % 3 == 0)
			x = (double)(int64_t)(next() % 2000001) / 1000.0 - 1000.0;
		char buf[64];
		const char *fmt = (i % 4 == 0) ? "%.17g" : (i % 4 == 1) ? "%.6f" : (i % 4 == 2) ? "%.9e" : "%g";
		snprintf(buf, sizeof buf, fmt, x);
		double v, ref = strtod(buf, NULL);
		if (pmm_number_parse(buf, strlen(buf), &v) != 0 || memcmp(&v, &ref, sizeof v) != 0)
			if (mismatches++ < 5)
				fprintf(stderr, "mismatch on '%s'\n", buf);
	}
	CHECK(mismatches == 0, "%d random numbers differ from strtod", mismatches);
}

int main(void)
{
	static check_step *const steps[] = {read_good, quoted_and_plain, bad_files, number_parser};
	return check_run(CHECK_STEPS(steps));
}
