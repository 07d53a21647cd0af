/* The wording helpers of "missing channel" and "unknown column" messages:
 * a user who sees the fields pmm found, the names it tried and the closest
 * one can fix the header or the map without guessing. */
#include "namematch.h"

#include <pmm/series.h>

#include <ctype.h>
#include <stdio.h>
#include <string.h>

size_t pmm_name_distance(const char *a, const char *b)
{
	size_t la = strlen(a), lb = strlen(b);
	enum { MAXN = 64 };
	if (la >= MAXN || lb >= MAXN)
		return (size_t)-1;
	size_t prev[MAXN], cur[MAXN];
	for (size_t j = 0; j <= lb; j++)
		prev[j] = j;
	for (size_t i = 1; i <= la; i++) {
		cur[0] = i;
		for (size_t j = 1; j <= lb; j++) {
			size_t sub = prev[j - 1] + (tolower((unsigned char)a[i - 1]) !=
						    tolower((unsigned char)b[j - 1]));
			size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
			cur[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
		}
		memcpy(prev, cur, (lb + 1) * sizeof *prev);
	}
	return prev[lb];
}

const char *pmm_name_closest(const char *want, const char *const *cand, size_t n)
{
	const char *best = NULL;
	size_t bd = (size_t)-1;
	for (size_t i = 0; i < n; i++) {
		size_t d = pmm_name_distance(want, cand[i]);
		if (!best || d < bd) {
			best = cand[i];
			bd = d;
		}
	}
	return best;
}

char *pmm_name_list(const char *const *field, size_t n, size_t max, char *buf, size_t size)
{
	size_t k = 0;
	buf[0] = '\0';
	for (size_t i = 0; i < n && i < max && k + 1 < size; i++) {
		char vis[96];
		pmm_series_text_visible(field[i], vis, sizeof vis);
		int w = snprintf(buf + k, size - k, "%s%s", i ? ", " : "", vis);
		k += w > 0 ? (size_t)w : 0;
	}
	if (n > max && k + 1 < size)
		snprintf(buf + k, size - k, ", ... (%zu fields)", n);
	return buf;
}
