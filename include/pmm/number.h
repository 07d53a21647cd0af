/* pmm/number.h: the decimal-number parser of every file pmm reads (logs,
 * runs lists, campaign values, CSV tables): exact (correctly rounded, as
 * strtod), locale-independent, and refusing NaN, Inf and hexadecimal forms,
 * which in a measurement file mean damage (lib/numparse.c); and the
 * shortest text that reads back to the same double, with CSV quoting, the
 * way every data file pmm writes holds its values (docs/outputs.md). */
#ifndef PMM_NUMBER_H
#define PMM_NUMBER_H

#include <stddef.h>
#include <stdio.h>

/* Parses a decimal number held in s[0..len) (no NUL needed): optional sign,
 * digits with an optional point, optional exponent; surrounding blanks are
 * allowed. Returns 0 and stores a correctly rounded double, or -1 for
 * anything else, including empty fields, "nan", "inf" and overflow. */
int pmm_number_parse(const char *s, size_t len, double *out);
/* The same with the decimal mark dec ('.' or ','). */
int pmm_number_parse_dec(const char *s, size_t len, char dec, double *out);

/* Scans one number of that form starting exactly at p (no leading blanks)
 * and not beyond end; returns the position just after it, or NULL. */
const char *pmm_number_scan(const char *p, const char *end, double *out);
const char *pmm_number_scan_dec(const char *p, const char *end, char dec, double *out);

/* ---- writing: the numbers of every data file pmm writes (lib/numtext.c) ---- */

/* Longest text pmm_number_text writes, with its NUL. */
#define PMM_REAL_TEXT_MAX 32

/* Writes v into buf as the shortest text that strtod reads back to the same
 * double ("%.Ng" with the smallest N from 1 to 17 that round-trips), the way
 * numbers go into every data file pmm writes (docs/outputs.md): 25 as "25",
 * 0.1 as "0.1", 1/3 as "0.33333333333333331". NaN is written as the empty
 * string (a missing value, NA to pandas and R), infinities as "Inf" and
 * "-Inf" (what pandas and R read as infinities). Returns buf; size is at
 * least PMM_REAL_TEXT_MAX. */
char *pmm_number_text(char *buf, size_t size, double v);

/* Writes pmm_number_text's text of v to f. Returns what fputs returns. */
int pmm_number_put(FILE *f, double v);

/* Writes s to f as one CSV field (RFC 4180): as it is when it holds no comma,
 * quote, newline or leading/trailing space, else in double quotes with its
 * quotes doubled. */
int pmm_number_put_field(FILE *f, const char *s);

#endif
