/* libFuzzer harness of the time-series CSV reader (lib/series.c): the input
 * is a run log. The header is read with pmm_series_header, then the file is
 * read asking for every distinct header name (up to 16), and once more for
 * the names of the shipped campaign's logs. On success every value must be
 * finite and every line number inside the file, as series.h promises. The
 * fuzz build shrinks the reader's block to 4 KiB (fuzz/Makefile), so lines
 * longer than a block are exercised too. The first byte of the input also
 * picks a [logs] layout (docs/campaign-format.md: header = none, a units
 * row, a separator, a decimal comma, Latin-1, skipped lines) for one more
 * pass through pmm_series_header_fmt and pmm_series_read_fmt. */
#include "fuzz_common.h"

#include <pmm/series.h>

#include <math.h>
#include <string.h>

static void check_series(const pmm_series *s, size_t nnames, size_t size)
{
	FUZZ_ASSERT(s->nrow > 0, "a series without rows");
	FUZZ_ASSERT(s->ncol == nnames, "%zu columns for %zu names", s->ncol, nnames);
	FUZZ_ASSERT(s->delimiter == ',' || s->delimiter == ';' || s->delimiter == '\t' ||
			    s->delimiter == ' ', "delimiter %d", s->delimiter);
	for (size_t i = 0; i < s->nrow; i++) {
		FUZZ_ASSERT(s->line[i] >= 1 && s->line[i] <= size + 1, "line %u", s->line[i]);
		/* >=: libcsv ends a row at a bare CR, so one physical line
		 * may hold several rows (files with old Mac line ends) */
		FUZZ_ASSERT(i == 0 || s->line[i] >= s->line[i - 1], "lines out of order");
		for (size_t j = 0; j < s->ncol; j++)
			FUZZ_ASSERT(isfinite(s->col[j][i]), "non-finite value at row %zu", i);
	}
}

static void read_columns(const char *path, const pmm_series_format *fmt, const char *const *names,
			 size_t n, size_t size)
{
	pmm_series *s = NULL;
	pmm_error err = {0};
	int st = pmm_series_read_fmt(path, fmt, names, n, &s, &err);
	if (fuzz_read_ok(st, &err, s))
		check_series(s, n, size);
	pmm_series_free(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file(0, "run.csv", data, size);
	char **hdr = NULL;
	size_t nf = 0;
	pmm_error err = {0};
	int st = pmm_series_header(path, &hdr, &nf, &err);
	if (st == PMM_OK) {
		const char *names[16];
		size_t n = 0;
		for (size_t f = 0; f < nf && n < 16; f++) {
			int dup = 0;
			for (size_t k = 0; k < nf; k++)
				dup |= k != f && !strcmp(hdr[k], hdr[f]);
			if (!dup)
				names[n++] = hdr[f];
		}
		read_columns(path, NULL, names, n, size);
	} else {
		fuzz_check_error(st, &err);
	}
	pmm_series_names_free(hdr, nf);
	static const char *const usual[] = {"time", "U", "y", "psi", "X", "Y", "N"};
	read_columns(path, NULL, usual, sizeof usual / sizeof usual[0], size);
	/* a layout from the first byte, read by column numbers and by name */
	if (size > 0) {
		unsigned b = data[0];
		static const char seps[4] = {0, ';', '\t', ' '};
		pmm_series_format fmt = {.skip_lines = b >> 6, .no_header = b & 1, .units_row = (b >> 1) & 1,
					 .separator = seps[(b >> 2) & 3], .decimal = (b >> 4) & 1 ? ',' : '.',
					 .latin1 = (b >> 5) & 1};
		pmm_series_header_info info;
		st = pmm_series_header_fmt(path, &fmt, &info, &err);
		if (st == PMM_OK) {
			for (size_t f = 0; f < info.nfield; f++)
				FUZZ_ASSERT(info.name[f] && (!info.unit || info.unit[f]), "field %zu", f);
			FUZZ_ASSERT(!info.unit || fmt.units_row, "a units row nobody asked for");
			pmm_series_header_info_free(&info);
		} else {
			fuzz_check_error(st, &err);
		}
		static const char *const numbered[] = {"#1", "#2", "#3"};
		read_columns(path, &fmt, numbered, 3, size);
		read_columns(path, &fmt, usual, sizeof usual / sizeof usual[0], size);
	}
	return 0;
}
