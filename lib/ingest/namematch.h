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

#pragma GCC visibility pop

#endif
