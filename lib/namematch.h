/* Private: the helpers that word "not found" messages: how far a found
 * name is from a wanted one, the closest candidate, and a list of found
 * fields with invisible characters shown. */
#ifndef PMM_NAMEMATCH_H
#define PMM_NAMEMATCH_H

#include <stddef.h>

#pragma GCC visibility push(hidden)

/* Edit distance (insertions, deletions, substitutions) between a and b,
 * ignoring ASCII case; names longer than 63 bytes count as far. */
size_t pmm_name_distance(const char *a, const char *b);

/* The candidate closest to want (NULL if n == 0). */
const char *pmm_name_closest(const char *want, const char *const *cand, size_t n);

/* "'a', 'b', '\xEF\xBB\xBFc'" into buf; after max fields "... (N fields)". */
char *pmm_name_list(const char *const *field, size_t n, size_t max, char *buf, size_t size);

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
