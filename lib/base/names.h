/* Private: the one lookup behind every enum's _name/_parse pair (a table
 * of names indexed by value), lib/names.c. */
#ifndef PMM_NAMES_H
#define PMM_NAMES_H

#include <stddef.h>

#pragma GCC visibility push(hidden)

/* The index of s among names[0..n) (exact match; NULL entries skipped), or
 * -1: the one lookup behind every enum's _parse. */
int pmm_name_index(const char *s, const char *const *names, size_t n);
/* names[i], or NULL when i is out of [0, n): behind every enum's _name. */
const char *pmm_name_at(const char *const *names, size_t n, int i);

/* Defines an enum's public pair over its table of names, indexed by value:
 *   int PARSE(const char *s)    the value named s, or -1;
 *   const char *NAME(int v)     v's name, or NULL out of [0, COUNT).
 * (The declarations, with the names documented, are in include/pmm/.) */
#define PMM_NAME_PAIR(PARSE, NAME, TABLE, COUNT)                          \
	int PARSE(const char *s) { return pmm_name_index(s, TABLE, COUNT); } \
	const char *NAME(int v) { return pmm_name_at(TABLE, COUNT, v); }

#pragma GCC visibility pop

#endif
