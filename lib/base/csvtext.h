/* Private: reading small CSV files of text fields (runs lists, trials, test
 * plans) row by row through libcsv, with comment lines ('#' in column 1) and
 * blank lines skipped and exact line numbers. */
#ifndef PMM_CSVTEXT_H
#define PMM_CSVTEXT_H

#include <pmm/error.h>
#include <stddef.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* Called once per row (the header row included) with the row's trimmed,
 * NUL-terminated fields (valid during the call only) and its first line.
 * Return PMM_OK to go on, or an error status (after filling err) to stop. */
typedef int (*pmm_csv_row_fn)(void *user, long line, char **field, size_t nfield);

/* Reads path; the delimiter (comma, semicolon or tab) is detected from the
 * first row. Returns PMM_OK, the callback's status, or PMM_EIO / PMM_EPARSE /
 * PMM_ENOMEM with err filled. */
int pmm_csv_each_row(const char *path, pmm_csv_row_fn fn, void *user, pmm_error *err);

#pragma GCC visibility pop

#endif
