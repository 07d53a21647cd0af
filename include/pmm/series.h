/* pmm/series.h: reading time-series CSV files (PMM run logs) with libcsv.
 *
 * A series file has an optional block of comment lines (starting with '#',
 * allowed anywhere), one header row naming the columns, then one row of
 * numbers per sample. The delimiter (comma, semicolon or tab) is detected
 * from the header row. A UTF-8 byte-order mark is skipped. How a lab's
 * export departs from that (a preamble, no header, a units row, blank-aligned
 * columns, a decimal comma, a Latin-1 header) is said by pmm_series_format. Only the columns the caller asks for are converted;
 * the others are checked for the field count only. Every problem is reported
 * with the file, the line and the field number (column), and what was
 * expected: ragged rows, empty fields, text in a number field, NaN or Inf,
 * missing or duplicated columns, an empty file. */
#ifndef PMM_SERIES_H
#define PMM_SERIES_H

#include <pmm/error.h>
#include <pmm/number.h>
#include <stddef.h>
#include <stdint.h>

/* The layout of a log, as the campaign's [logs] keys give it
 * (docs/campaign-format.md). All zero is the default layout. */
typedef struct pmm_series_format {
	long skip_lines;     /* physical lines skipped before anything is read (a
			      * preamble of free text); header_line = N is skip_lines = N-1 */
	int no_header;       /* header = none: the columns are named "#1", "#2", ... */
	int units_row;       /* the line after the header holds the units */
	char separator;      /* 0 detect (, ; tab), or ',', ';', '\t', ' ' (any run of blanks) */
	char decimal;        /* 0 or '.': decimal point; ',': decimal comma */
	int latin1;          /* encoding = latin1: header text is converted to UTF-8 */
} pmm_series_format;

/* The header of a log as read: field names (as written, trimmed), the units
 * row if the format has one, and where the header was. */
typedef struct pmm_series_header_info {
	size_t nfield;
	char **name;         /* name[f], NUL-terminated UTF-8 */
	char **unit;         /* unit[f] from the units row, or NULL without one */
	long line;           /* the header's line (0 with header = none) */
	long data_line;      /* the first data line */
	char delimiter;      /* as detected or given; ' ' for blank-separated */
	int bom;             /* the file started with a UTF-8 byte-order mark */
} pmm_series_header_info;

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

/* pmm_series_read for a given layout (fmt NULL: the default). A requested
 * name "#N" is the N-th field (1-based) whatever the header says. */
int pmm_series_read_fmt(const char *path, const pmm_series_format *fmt,
			const char *const *names, size_t nnames, pmm_series **out,
			pmm_error *err);

/* Reads the header (and units row) of path in layout fmt into *info, which
 * the caller releases with pmm_series_header_info_free. With header = none
 * the names are "#1".."#n", n from the first data row. A header that is not
 * UTF-8 is an error naming the byte and its column, unless fmt->latin1. */
int pmm_series_header_fmt(const char *path, const pmm_series_format *fmt,
			  pmm_series_header_info *info, pmm_error *err);
void pmm_series_header_info_free(pmm_series_header_info *info);

/* Splits a header field "Fy [N]", "Fy (N)" or "Fy/N" into the name "Fy"
 * and the unit "N" (both trimmed, into the buffers given). Returns 1 when a
 * unit was found, 0 when the field is a bare name (copied to name). */
int pmm_series_header_split(const char *field, char *name, size_t namesize, char *unit,
		     size_t unitsize);

/* The column number N of a column reference "#N" (N >= 1), else 0. */
long pmm_series_column_number(const char *name);

/* Writes s into buf for a message, with invisible characters shown: bytes
 * outside printable ASCII as \xHH, a tab as \t, and quotes around the text so
 * that leading and trailing blanks show. Returns buf. */
char *pmm_series_text_visible(const char *s, char *buf, size_t size);

/* Reads only the header row of path: *names (caller frees with
 * pmm_series_names_free) receives the nfield column names. */
int pmm_series_header(const char *path, char ***names, size_t *nfield,
		      pmm_error *err);
void pmm_series_names_free(char **names, size_t n);

void pmm_series_free(pmm_series *s);

#endif
