/* Private: the one growth rule of libpmm's appendable arrays (lib/grow.c):
 * room for one more element, the capacity doubled when it runs out. */
#ifndef PMM_GROW_H
#define PMM_GROW_H

#include <stddef.h>

#pragma GCC visibility push(hidden)

/* Room for element n of arr (elements of size bytes, *cap allocated): arr
 * itself while n < *cap, else arr reallocated to twice *cap elements (first
 * when *cap is 0) and *cap updated. NULL when out of memory, with arr and
 * *cap as they were (the caller still owns arr). */
void *pmm_grow(void *arr, size_t n, size_t *cap, size_t size, size_t first);

#pragma GCC visibility pop

#endif
