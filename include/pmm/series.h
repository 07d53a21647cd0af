/* pmm/series.h: reading time-series CSV files (PMM run logs) with libcsv.
 *
 * A series file has an optional block of comment lines (starting with '#',
 * allowed anywhere), one header row naming the columns, then one row of
 * numbers per sample. The delimiter (comma, semicolon or tab) is detected
 * from the header row. Only the columns the caller asks for are converted;
 * the others are checked for the field count only. Every problem is reported
 * with the file, the line and the field number (column), and what was
 * expected: ragged rows, empty fields, text in a number field, NaN or Inf,
 * missing or duplicated columns, an empty file. */
#ifndef PMM_SERIES_H
#define PMM_SERIES_H

#include <pmm/error.h>
#include <stddef.h>
#include <stdint.h>

/* The requested columns of one file, in the order they were requested. */
typedef struct pmm_series {
	size_t nrow;        /* samples (data rows) */
	size_t ncol;        /* requested columns */
	double **col;       /* col[j][i]: column j, sample i */
	uint32_t *line;     /* line[i]: the file line of sample i (for messages) */
	size_t nfield;      /* fields per row in the file */
	char delimiter;     /* ',', ';' or '\t' */
	char **name;        /* name[j]: the header name of column j */
} pmm_series;

/* Reads the columns names[0..nnames) of the CSV file path (names are matched
 * exactly after trimming blanks; the match is case-sensitive). On success
 * *out is a new series the caller frees with pmm_series_free.
 * Errors: PMM_EIO (cannot open/read), PMM_EPARSE (syntax, ragged row, empty
 * field, text for a number, NaN/Inf), PMM_ENOTFOUND (a requested column is
 * missing), PMM_EDATA (a requested column named twice in the header; no
 * header; no data rows), PMM_ENOMEM. err (may be NULL) says where. */
int pmm_series_read(const char *path, const char *const *names, size_t nnames,
		    pmm_series **out, pmm_error *err);

/* Reads only the header row of path: *names (caller frees with
 * pmm_series_names_free) receives the nfield column names. */
int pmm_series_header(const char *path, char ***names, size_t *nfield,
		      pmm_error *err);
void pmm_series_names_free(char **names, size_t n);

void pmm_series_free(pmm_series *s);

/* Parses a decimal number held in s[0..len) (no NUL needed): optional sign,
 * digits with an optional point, optional exponent; surrounding blanks are
 * allowed. Returns 0 and stores a correctly rounded double, or -1 for
 * anything else, including empty fields, "nan", "inf" and overflow. */
int pmm_parse_number(const char *s, size_t len, double *out);

/* Scans one number of that form starting exactly at p (no leading blanks)
 * and not beyond end; returns the position just after it, or NULL. */
const char *pmm_scan_number(const char *p, const char *end, double *out);

#endif
