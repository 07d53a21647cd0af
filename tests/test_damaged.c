/* Damaged run logs through the library's reader (issue 9, docs/robustness.md):
 * a log that changes while it is read, truncated in every way a crashed
 * logger or a full disk leaves it, rows that straddle the reader's 1 MiB
 * read blocks, binary garbage, a folder in place of a file; and a runs list
 * edited in a spreadsheet, with a cell that runs over several lines.
 *
 * "Changes while read" is made deterministic with a FIFO: a child process
 * is the logger, and however the scheduler interleaves its writes with the
 * reader's reads, the bytes the reader sees are exactly those written. Each
 * case checks the status, the line and column of the error and its text, or,
 * for an accepted log, every value against the same log read from a plain
 * file. */
#include "check.h"
#include "tmpdir.h"

#include <pmm/campaign.h>
#include <pmm/series.h>

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static char dir[64];

static const char *const names[] = {"time", "Y", "N"};
#define NNAMES 3

static void path_of(char *buf, size_t size, const char *name)
{
	snprintf(buf, size, "%s/%s", dir, name);
}

static void put(const char *name, const char *text)
{
	char p[128];
	path_of(p, sizeof p, name);
	CHECK(test_write_text(p, text) == 0, "cannot write %s", p);
}

/* A log of n rows: line 1 a comment, line 2 the header, rows from line 3. */
static char *make_log(size_t n)
{
	size_t cap = 64 + n * 48, k = 0;
	char *s = malloc(cap);
	k += (size_t)snprintf(s + k, cap - k, "# logger v1\ntime,X,Y,N\n");
	for (size_t i = 0; i < n; i++)
		k += (size_t)snprintf(s + k, cap - k, "%zu.25,%zu,-%zu.5,%zue-3\n", i, i % 7, i, i);
	return s;
}

static void pause_ms(long ms)
{
	struct timespec ts = {0, ms * 1000000L};
	nanosleep(&ts, NULL);
}

/* Forks a logger that writes the pieces to the FIFO `name` with a pause
 * between them, then closes it. Returns the child's pid. */
static pid_t logger(const char *name, const char *const *piece, size_t npiece)
{
	char p[128];
	path_of(p, sizeof p, name);
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		int fd = open(p, O_WRONLY);  /* blocks until the reader opens */
		if (fd < 0)
			_exit(3);
		for (size_t i = 0; i < npiece; i++) {
			size_t len = strlen(piece[i]), off = 0;
			while (off < len) {
				ssize_t w = write(fd, piece[i] + off, len - off);
				if (w < 0)
					_exit(errno == EPIPE ? 0 : 4);
				off += (size_t)w;
			}
			pause_ms(20);
		}
		close(fd);
		_exit(0);
	}
	return pid;
}

static int read_fifo(const char *name, const char *const *piece, size_t npiece, pmm_series **s,
		     pmm_error *err)
{
	char p[128];
	path_of(p, sizeof p, name);
	unlink(p);
	CHECK(mkfifo(p, 0600) == 0, "mkfifo %s: %s", p, strerror(errno));
	pid_t pid = logger(name, piece, npiece);
	int st = pmm_series_read(p, names, NNAMES, s, err);
	int ws = 0;
	waitpid(pid, &ws, 0);
	CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "the logger process failed (%d)", ws);
	return st;
}

static int read_file(const char *name, pmm_series **s, pmm_error *err)
{
	char p[128];
	path_of(p, sizeof p, name);
	return pmm_series_read(p, names, NNAMES, s, err);
}

static int same_series(const pmm_series *a, const pmm_series *b)
{
	if (!a || !b || a->nrow != b->nrow || a->ncol != b->ncol)
		return 0;
	for (size_t j = 0; j < a->ncol; j++)
		if (memcmp(a->col[j], b->col[j], a->nrow * sizeof(double)) != 0)
			return 0;
	for (size_t i = 0; i < a->nrow; i++)
		if (a->line[i] != b->line[i])
			return 0;
	return 1;
}

/* The error's text holds want. */
static int says(const pmm_error *e, const char *want)
{
	return strstr(e->text, want) != NULL;
}

/* A log that grows while it is read (the logger still writing, pieces cut
 * mid-row and mid-number) reads exactly as the finished file. */
static void test_growing(void)
{
	char *log = make_log(200);
	put("whole.csv", log);
	size_t n = strlen(log);
	char *a = strndup(log, n / 3 + 1), *b = strndup(log + n / 3 + 1, n / 3),
	     *c = strdup(log + n / 3 + 1 + n / 3);
	const char *piece[] = {a, b, c};
	pmm_series *s = NULL, *ref = NULL;
	pmm_error err = {0}, e2 = {0};
	int st = read_fifo("grow.fifo", piece, 3, &s, &err);
	CHECK(st == PMM_OK, "growing log: %s", err.text);
	CHECK(read_file("whole.csv", &ref, &e2) == PMM_OK, "%s", e2.text);
	CHECK(same_series(s, ref), "the growing log reads differently from the finished file");
	CHECK(s && s->nrow == 200, "rows %zu", s ? s->nrow : 0);
	pmm_series_free(s);
	pmm_series_free(ref);
	free(a);
	free(b);
	free(c);
	free(log);
}

/* The logger dies in the middle of a row: the reader stops at that line. */
static void test_writer_dies_mid_row(void)
{
	char *log = make_log(50);
	char *cut = strstr(log, "\n40.25,");  /* row 41 is line 43 */
	cut[1 + 9] = '\0';                     /* "40.25,5,-" */
	const char *piece[] = {log};
	pmm_series *s = NULL;
	pmm_error err = {0};
	int st = read_fifo("dies.fifo", piece, 1, &s, &err);
	CHECK(st == PMM_EPARSE, "status %d (%s)", st, err.text);
	CHECK(err.line == 43 && err.column == 3, "at %ld:%ld, expected 43:3", err.line, err.column);
	CHECK(says(&err, "column 'Y': expected a finite decimal number, found '-'"), "%s", err.text);
	CHECK(s == NULL, "a series was returned");
	free(log);
}

/* The logger restarts and writes its header again in the same file: the
 * second header is a row of text where numbers belong. */
static void test_logger_restarts(void)
{
	char *first = make_log(10), *again = make_log(10);
	const char *piece[] = {first, again};
	pmm_series *s = NULL;
	pmm_error err = {0};
	int st = read_fifo("restart.fifo", piece, 2, &s, &err);
	CHECK(st == PMM_EPARSE, "status %d (%s)", st, err.text);
	/* 2 + 10 lines, the repeated comment (13) is skipped, its header is 14 */
	CHECK(err.line == 14 && err.column == 1, "at %ld:%ld, expected 14:1", err.line, err.column);
	CHECK(says(&err, "column 'time': expected a finite decimal number, found 'time'"), "%s",
	      err.text);
	free(first);
	free(again);
}

/* The file is replaced between the header read and the data read, as
 * pmm_analysis does them (lib/analysis.c): by one with its columns in
 * another order (read by name: the same numbers), or by its own first half
 * cut mid-row, or by a header with nothing after it. */
static void test_replaced_between_reads(void)
{
	put("moving.csv", "time,X,Y,N\n0,1,2,3\n1,4,5,6\n");
	char p[128];
	path_of(p, sizeof p, "moving.csv");
	char **hdr = NULL;
	size_t nh = 0;
	pmm_error err = {0};
	CHECK(pmm_series_header(p, &hdr, &nh, &err) == PMM_OK && nh == 4, "header: %s", err.text);
	pmm_series_names_free(hdr, nh);
	put("moving.csv", "N,Y,X,time\n3,2,1,0\n6,5,4,1\n");
	pmm_series *s = NULL;
	CHECK(pmm_series_read(p, names, NNAMES, &s, &err) == PMM_OK, "%s", err.text);
	if (s) {
		CHECK(s->col[0][1] == 1 && s->col[1][1] == 5 && s->col[2][1] == 6,
		      "columns swapped on disk read wrongly: %g %g %g", s->col[0][1], s->col[1][1],
		      s->col[2][1]);
	}
	pmm_series_free(s);
	s = NULL;
	put("moving.csv", "time,X,Y,N\n0,1,2,3\n1,4");
	CHECK(pmm_series_read(p, names, NNAMES, &s, &err) == PMM_EPARSE, "cut: %s", err.text);
	CHECK(err.line == 3 && says(&err, "ragged row: 2 fields where the header has 4"), "%ld: %s",
	      err.line, err.text);
	put("moving.csv", "time,X,Y,N\n");
	CHECK(pmm_series_read(p, names, NNAMES, &s, &err) == PMM_EDATA, "empty: %s", err.text);
	CHECK(says(&err, "no data rows after the header"), "%s", err.text);
	put("moving.csv", "");
	CHECK(pmm_series_read(p, names, NNAMES, &s, &err) == PMM_EDATA, "zero bytes: %s", err.text);
	CHECK(says(&err, "empty file: no header row"), "%s", err.text);
	CHECK(s == NULL, "a series was returned");
}

/* Every way a truncation can cut the last row, and what the reader says.
 * The one it cannot see: a cut inside the last field that leaves a shorter
 * valid number, which looks like a file without a final newline
 * (docs/robustness.md). */
static void test_truncated_last_row(void)
{
	static const struct {
		const char *tail;  /* after "time,X,Y,N\n0,1,2,3\n" */
		int status;
		long line, column;
		const char *text;
	} cases[] = {
		{"1,4,5", PMM_EPARSE, 3, 4, "ragged row: 3 fields where the header has 4"},
		{"1,4,5,", PMM_EPARSE, 3, 4, "empty field in column 'N'"},
		{"1,4,5,6e", PMM_EPARSE, 3, 4, "found '6e'"},
		{"1,4,5,-", PMM_EPARSE, 3, 4, "found '-'"},
		{"1,4,5,6.", PMM_OK, 0, 0, NULL},  /* "6." is a number */
		{"1,4,5,6", PMM_OK, 0, 0, NULL},   /* no final newline: accepted */
		{"1,4,\"5", PMM_EPARSE, 0, 0, "unterminated quoted field"},
		{"1,4,5,6\r", PMM_OK, 0, 0, NULL}, /* CRLF cut after the CR */
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		char text[128];
		snprintf(text, sizeof text, "time,X,Y,N\n0,1,2,3\n%s", cases[i].tail);
		put("cut.csv", text);
		pmm_series *s = NULL;
		pmm_error err = {0};
		pmm_error_clear(&err);
		int st = read_file("cut.csv", &s, &err);
		CHECK(st == cases[i].status, "'%s': status %d, expected %d (%s)", cases[i].tail, st,
		      cases[i].status, err.text);
		if (cases[i].text) {
			CHECK(says(&err, cases[i].text), "'%s': %s", cases[i].tail, err.text);
			if (cases[i].line)
				CHECK(err.line == cases[i].line && err.column == cases[i].column,
				      "'%s': at %ld:%ld", cases[i].tail, err.line, err.column);
		} else if (s) {
			CHECK(s->nrow == 2, "'%s': %zu rows", cases[i].tail, s->nrow);
		}
		pmm_series_free(s);
	}
}

/* A log of some 2.5 MB: rows straddle the reader's 1 MiB blocks, and a
 * comment line longer than a block is skipped whole. */
static void test_block_boundaries(void)
{
	const size_t n = 60000;
	char *log = make_log(n);
	size_t len = strlen(log);
	char p[128];
	path_of(p, sizeof p, "big.csv");
	FILE *f = fopen(p, "wb");
	CHECK(f != NULL, "cannot write %s", p);
	if (!f) {
		free(log);
		return;
	}
	size_t half = len / 2;
	while (log[half] != '\n')
		half++;
	fwrite(log, 1, half + 1, f);
	fputc('#', f);
	for (size_t i = 0; i < (3u << 19); i++)  /* 1.5 MiB of comment */
		fputc('x', f);
	fputc('\n', f);
	fwrite(log + half + 1, 1, len - half - 1, f);
	fclose(f);
	pmm_series *s = NULL;
	pmm_error err = {0};
	int st = pmm_series_read(p, names, NNAMES, &s, &err);
	CHECK(st == PMM_OK, "big log: %s", err.text);
	if (s) {
		CHECK(s->nrow == n, "rows %zu, expected %zu", s->nrow, n);
		int ok = 1;
		for (size_t i = 0; i < s->nrow && ok; i++) {
			char num[32];
			snprintf(num, sizeof num, "%zue-3", i);
			ok = s->col[0][i] == (double)i + 0.25 && s->col[1][i] == -((double)i + 0.5) &&
			     s->col[2][i] == strtod(num, NULL);
		}
		CHECK(ok, "a value across a block boundary was read wrongly");
		CHECK(s->line[n - 1] == n + 3, "last line %u, expected %zu", s->line[n - 1], n + 3);
	}
	pmm_series_free(s);
	free(log);
}

/* Not a log at all. */
static void test_not_a_log(void)
{
	char p[128];
	path_of(p, sizeof p, "garbage.bin");
	FILE *f = fopen(p, "wb");
	unsigned x = 12345;
	for (int i = 0; i < 5000 && f; i++) {
		x = x * 1103515245u + 12345u;
		fputc((int)(x >> 16) & 0xff, f);
	}
	if (f)
		fclose(f);
	pmm_series *s = NULL;
	pmm_error err = {0};
	int st = pmm_series_read(p, names, NNAMES, &s, &err);
	CHECK(st == PMM_EPARSE || st == PMM_ENOTFOUND || st == PMM_EDATA, "garbage: status %d", st);
	CHECK(err.text[0] != '\0' && s == NULL, "garbage: no message");
	put("nul.csv", "time,X,Y,N\n0,1,2,3\n");
	path_of(p, sizeof p, "nul.csv");
	f = fopen(p, "ab");
	if (f) {
		fwrite("1,2,\0\0\0,3\n", 1, 10, f);  /* in a requested column */
		fclose(f);
	}
	st = pmm_series_read(p, names, NNAMES, &s, &err);
	CHECK(st == PMM_EPARSE && err.line == 3 && err.column == 3, "NUL bytes: %d at %ld:%ld (%s)",
	      st, err.line, err.column, err.text);
	st = pmm_series_read(dir, names, NNAMES, &s, &err);
	CHECK(st == PMM_EIO && says(&err, "is a folder, not a file"), "a folder: %d %s", st, err.text);
	path_of(p, sizeof p, "no-such-log.csv");
	st = pmm_series_read(p, names, NNAMES, &s, &err);
	CHECK(st == PMM_EIO && says(&err, "cannot open") && says(&err, "No such file"),
	      "missing: %d %s", st, err.text);
}

/* A spreadsheet cell with line breaks: a line inside the quotes that starts
 * with '#', or is blank, is part of the cell, not a comment or a blank line
 * (lib/csvtext.c once decided that from the fields already read, which
 * missed a first field running over). */
static void test_multiline_cell(void)
{
	put("ml.ini", "[campaign]\nname = ml\nruns = ml-runs.csv\n[ship]\nlpp = 8\nbeam = 1\n"
		      "draught = 0.5\nmass = 4000\n");
	put("ml-runs.csv", "id,file,mode,h_T,speed,note\n\"A1\n# part of the id\n\n\",r.csv,A,11.9,0.5,"
			   "\"two\n\nlines\"\nA2,r.csv,A,11.9,0.5,\n");
	char p[128];
	path_of(p, sizeof p, "ml.ini");
	pmm_campaign *c = NULL;
	pmm_error err = {0};
	int st = pmm_campaign_read(p, &c, &err);
	CHECK(st == PMM_OK, "multi-line cells: %s", err.text);
	if (c) {
		CHECK(c->nrun == 2, "%zu runs", c->nrun);
		CHECK(!strcmp(c->run[0].id, "A1\n# part of the id\n\n"), "id [%s]", c->run[0].id);
		CHECK(c->nrun == 2 && c->run[1].line == 8, "second run on line %ld",
		      c->nrun == 2 ? c->run[1].line : 0L);
	}
	pmm_campaign_free(c);
}

int main(void)
{
	static check_step *const steps[] = {test_growing, test_writer_dies_mid_row, test_logger_restarts,
					    test_replaced_between_reads, test_truncated_last_row,
					    test_block_boundaries, test_not_a_log, test_multiline_cell};
	return test_tmpdir_main(dir, sizeof dir, "damaged", CHECK_STEPS(steps));
}
