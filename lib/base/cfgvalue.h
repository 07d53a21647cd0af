/* Private helpers shared by the campaign reader and other INI/CSV readers:
 * "number [unit]" values, yes/no flags, and whitespace tokenising. */
#ifndef PMM_CFGVALUE_H
#define PMM_CFGVALUE_H

#include <pmm/units.h>
#include <stddef.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* Parses "<number> [unit]" for quantity q; the unit defaults to def_unit when
 * absent. *si receives the value in SI. On failure returns -1 and writes a
 * message into msg. */
int pmm_cfg_quantity(const char *text, pmm_dimension q, const char *def_unit, double *si,
		     char *msg, size_t msgsize);

/* Parses a plain number (the whole text). */
int pmm_cfg_number(const char *text, double *out, char *msg, size_t msgsize);

/* Parses yes/no/true/false/on/off/1/0. */
int pmm_cfg_flag(const char *text, int *out, char *msg, size_t msgsize);

/* Splits text into at most max whitespace-separated tokens (double quotes
 * group); tokens are copied into buf (size bufsize). Returns the token count
 * or -1 when there are more than max tokens, a quote is unterminated or buf
 * is too small. */
int pmm_cfg_tokens(const char *text, char **tok, int max, char *buf, size_t bufsize);

#pragma GCC visibility pop

#endif
