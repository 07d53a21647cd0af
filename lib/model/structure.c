/* The equation structure of eq. (5) and the terms each test mode identifies,
 * as text tables parsed on demand: eq. (5) here, the terms of each mode in
 * the mode table (lib/mode.c), which tests/test_mode.c checks against
 * docs/design-matrices.md. */
#include <pmm/structure.h>
#include <pmm/mode.h>

#include <string.h>

static const char *const eq5[3] = {
	"u. 0 n nn vv rr dd vr vvn ddn",
	"v. r. 0 n v r d vn dn v|v| r|r| d|d| ddd vvr vrr",
	"v. r. 0 n v r d vn dn v|v| r|r| d|d| ddd vvr vrr",
};

const char *pmm_structure_text(int eq, int mode)
{
	if (eq < PMM_EQ_X || eq > PMM_EQ_N)
		return NULL;
	if (mode == 0)
		return eq5[eq];
	const pmm_mode_desc *d = pmm_mode_find(mode);
	if (!d)
		return NULL;
	return eq == PMM_EQ_X ? d->terms_x : d->terms_yn;
}

int pmm_structure_parse_terms(const char *list, pmm_term *out, size_t max, size_t *n, pmm_error *err)
{
	*n = 0;
	const char *p = list;
	for (;;) {
		while (*p == ' ' || *p == ',' || *p == '\t')
			p++;
		if (!*p)
			return PMM_OK;
		const char *e = p;
		while (*e && *e != ' ' && *e != ',' && *e != '\t')
			e++;
		char buf[64];
		size_t len = (size_t)(e - p);
		if (len >= sizeof buf)
			return pmm_error_set(err, PMM_EPARSE, NULL, 0, (long)(p - list) + 1,
					     "term too long in '%s'", list);
		memcpy(buf, p, len);
		buf[len] = '\0';
		if (*n == max)
			return pmm_error_set(err, PMM_ERANGE, NULL, 0, (long)(p - list) + 1,
					     "more than %zu terms", max);
		pmm_error e1 = {0};
		int st = pmm_term_parse(buf, &out[*n], &e1);
		if (st != PMM_OK)
			return pmm_error_set(err, st, NULL, 0, (long)(p - list) + e1.column,
					     "in '%s': %s", list, e1.text);
		(*n)++;
		p = e;
	}
}

int pmm_structure_terms(int eq, int mode, pmm_term *out, size_t max, size_t *n)
{
	const char *s = pmm_structure_text(eq, mode);
	if (!s)
		return PMM_EINVAL;
	return pmm_structure_parse_terms(s, out, max, n, NULL);
}

int pmm_structure_add_modes(int eq, const char *modes, pmm_term *out, size_t max, size_t *n)
{
	if (!modes || !out || !n)
		return PMM_EINVAL;
	for (const char *m = modes; *m; m++) {
		pmm_term t[64];
		size_t k = 0;
		int st = pmm_structure_terms(eq, *m, t, 64, &k);
		if (st != PMM_OK)
			return st;
		for (size_t i = 0; i < k; i++) {
			int have = 0;
			for (size_t j = 0; j < *n && !have; j++)
				have = pmm_term_equal(&out[j], &t[i]);
			if (have)
				continue;
			if (*n == max)
				return PMM_ERANGE;
			out[(*n)++] = t[i];
		}
	}
	return PMM_OK;
}

int pmm_structure_astern_term(const pmm_term *t)
{
	for (int f = 0; f < PMM_F_COUNT; f++)
		if (t->e[f] && f != PMM_F_N && f != PMM_F_AN)
			return 0;
	return 1;
}
