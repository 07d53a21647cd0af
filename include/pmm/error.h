/* pmm/error.h: status codes, their text, and the error record that carries
 * where a problem was found (file, line, column) and what was expected.
 *
 * Every libpmm function that can fail returns an int status: PMM_OK (0) or
 * one of the negative codes below. Functions that read files also fill a
 * caller-provided pmm_error (which may be NULL when the caller does not want
 * the details). The library never prints, never exits and never aborts. */
#ifndef PMM_ERROR_H
#define PMM_ERROR_H

#include <stddef.h>

enum {
	PMM_OK = 0,
	PMM_EINVAL = -1,     /* invalid argument (a programming error of the caller) */
	PMM_ENOMEM = -2,     /* out of memory */
	PMM_EIO = -3,        /* a file could not be opened, read or written */
	PMM_EPARSE = -4,     /* malformed input: syntax, ragged rows, text for a number */
	PMM_EDATA = -5,      /* well-formed input whose values are unusable */
	PMM_ERANGE = -6,     /* a value outside its admissible range */
	PMM_ESINGULAR = -7,  /* rank-deficient or singular problem */
	PMM_EDIVERGE = -8,   /* a computation diverged (non-finite state, runaway) */
	PMM_ENOTFOUND = -9,  /* a named thing (channel, run, term, condition) is missing */
	PMM_EFAILED = -10    /* a numerical method failed to converge */
};

/* The longest text an error record holds; longer messages are truncated. */
#define PMM_ERROR_TEXT_MAX 512
#define PMM_ERROR_PATH_MAX 512

/* Where and what. line and column are 1-based; 0 means "not applicable".
 * For CSV files the column is the field number (1 = first field). */
typedef struct pmm_error {
	int code;
	char file[PMM_ERROR_PATH_MAX];
	long line;
	long column;
	char text[PMM_ERROR_TEXT_MAX];
} pmm_error;

/* A short constant text for a status code; never NULL. */
const char *pmm_error_string(int code);

/* Clears a record (code PMM_OK, empty strings). err may be NULL. */
void pmm_error_clear(pmm_error *err);

/* Fills err (if not NULL) and returns code, so that a caller may write
 * `return pmm_error_set(err, PMM_EPARSE, path, line, col, "...", ...);`.
 * file may be NULL. */
int pmm_error_set(pmm_error *err, int code, const char *file, long line,
		  long column, const char *fmt, ...)
	__attribute__((format(printf, 6, 7)));

/* Writes "file:line:column: text" (the parts that apply) into buf.
 * Returns buf. */
char *pmm_error_format(const pmm_error *err, char *buf, size_t size);

/* Switches off GSL's default error handler (which aborts) for the whole
 * process, once: libpmm calls it before every use of GSL, from any thread;
 * only the first call sets the handler (a program that installs its own
 * GSL handler afterwards keeps it). Exposed for programs that call GSL
 * themselves. */
void pmm_error_gsl_quiet(void);

#endif
