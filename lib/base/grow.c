/* The one growth rule of libpmm's appendable arrays (grow.h). */
#include "grow.h"

#include <stdint.h>
#include <stdlib.h>

void *pmm_grow(void *arr, size_t n, size_t *cap, size_t size, size_t first)
{
	if (n < *cap)
		return arr;
	size_t c = *cap ? 2 * *cap : first;
	if (size && c > SIZE_MAX / size)
		return NULL;
	void *a = realloc(arr, c * size);
	if (!a)
		return NULL;
	*cap = c;
	return a;
}
