/* libFuzzer harness of the time-series CSV reader (lib/series.c): the input
 * is a run log. The header is read with pmm_series_header, then the file is
 * read asking for every distinct header name (up to 16), and once more for
 * the names of the shipped campaign's logs. On success every value must be
 * finite and every line number inside the file, as series.h promises. The
 * fuzz build shrinks the reader's block to 4 KiB (fuzz/Makefile), so lines
 * longer than a block are exercised too. */
#include "fuzz_common.h"

#include <pmm/series.h>

#include <math.h>
#include <string.h>

static void check_series(const pmm_series *s, size_t nnames, size_t size)
{
	FUZZ_ASSERT(s->nrow > 0, "a series without rows");
	FUZZ_ASSERT(s->ncol == nnames, "%zu columns for %zu names", s->ncol, nnames);
	FUZZ_ASSERT(s->delimiter == ',' || s->delimiter == ';' || s->delimiter == '\t',
		    "delimiter %d", s->delimiter);
	for (size_t i = 0; i < s->nrow; i++) {
		FUZZ_ASSERT(s->line[i] >= 1 && s->line[i] <= size + 1, "line %u", s->line[i]);
		/* >=: libcsv ends a row at a bare CR, so one physical line
		 * may hold several rows (files with old Mac line ends) */
		FUZZ_ASSERT(i == 0 || s->line[i] >= s->line[i - 1], "lines out of order");
		for (size_t j = 0; j < s->ncol; j++)
			FUZZ_ASSERT(isfinite(s->col[j][i]), "non-finite value at row %zu", i);
	}
}

static void read_columns(const char *path, const char *const *names, size_t n, size_t size)
{
	pmm_series *s = NULL;
	pmm_error err;
	int st = pmm_series_read(path, names, n, &s, &err);
	if (st == PMM_OK)
		check_series(s, n, size);
	else {
		fuzz_check_error(st, &err);
		FUZZ_ASSERT(s == NULL, "output set on failure");
	}
	pmm_series_free(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file(0, "run.csv", data, size);
	char **hdr = NULL;
	size_t nf = 0;
	pmm_error err;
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
		read_columns(path, names, n, size);
	} else {
		fuzz_check_error(st, &err);
	}
	pmm_series_names_free(hdr, nf);
	static const char *const usual[] = {"time", "U", "y", "psi", "X", "Y", "N"};
	read_columns(path, usual, sizeof usual / sizeof usual[0], size);
	return 0;
}
