/* pmm/number.h: the decimal-number parser of every file pmm reads (logs,
 * runs lists, campaign values, CSV tables): exact (correctly rounded, as
 * strtod), locale-independent, and refusing NaN, Inf and hexadecimal forms,
 * which in a measurement file mean damage (lib/numparse.c). */
#ifndef PMM_NUMBER_H
#define PMM_NUMBER_H

#include <stddef.h>

/* Parses a decimal number held in s[0..len) (no NUL needed): optional sign,
 * digits with an optional point, optional exponent; surrounding blanks are
 * allowed. Returns 0 and stores a correctly rounded double, or -1 for
 * anything else, including empty fields, "nan", "inf" and overflow. */
int pmm_parse_number(const char *s, size_t len, double *out);
/* The same with the decimal mark dec ('.' or ','). */
int pmm_parse_number_dec(const char *s, size_t len, char dec, double *out);

/* Scans one number of that form starting exactly at p (no leading blanks)
 * and not beyond end; returns the position just after it, or NULL. */
const char *pmm_scan_number(const char *p, const char *end, double *out);
const char *pmm_scan_number_dec(const char *p, const char *end, char dec, double *out);

#endif
