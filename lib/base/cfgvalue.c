/* Values of configuration files: numbers with optional units, flags and
 * tokens. Kept apart so that the campaign file, the test plan and the trials
 * file read values the same way and word their errors alike. */
#include "cfgvalue.h"

#include <pmm/error.h>
#include <pmm/number.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

int pmm_cfg_number(const char *text, double *out, char *msg, size_t msgsize)
{
	if (pmm_number_parse(text, strlen(text), out) != 0) {
		snprintf(msg, msgsize, "expected a finite number, found '%s'", text);
		return -1;
	}
	return 0;
}

int pmm_cfg_tokens(const char *text, char **tok, int max, char *buf, size_t bufsize)
{
	int n = 0;
	size_t k = 0;
	const char *p = text;
	for (;;) {
		while (*p == ' ' || *p == '\t')
			p++;
		if (!*p)
			return n;
		if (n == max)
			return -1;
		tok[n++] = buf + k;
		int quoted = (*p == '"');
		if (quoted)
			p++;
		while (*p && (quoted ? *p != '"' : (*p != ' ' && *p != '\t'))) {
			if (k + 1 >= bufsize)
				return -1;
			buf[k++] = *p++;
		}
		if (quoted) {
			if (*p != '"')
				return -1;
			p++;
		}
		if (k + 1 >= bufsize)
			return -1;
		buf[k++] = '\0';
	}
}

int pmm_cfg_quantity(const char *text, pmm_dimension q, const char *def_unit, double *si,
		     char *msg, size_t msgsize)
{
	char buf[256], *tok[3];
	int n = pmm_cfg_tokens(text, tok, 2, buf, sizeof buf);
	if (n < 1) {
		snprintf(msg, msgsize, "expected a number with an optional %s unit, found '%s'",
			 pmm_units_dimension_name(q), text);
		return -1;
	}
	double v, f;
	if (pmm_cfg_number(tok[0], &v, msg, msgsize) != 0)
		return -1;
	const char *unit = n == 2 ? tok[1] : def_unit;
	if (pmm_units_factor(q, unit, &f) != PMM_OK) {
		char list[160];
		snprintf(msg, msgsize, "unknown %s unit '%s' (expected one of: %s)", pmm_units_dimension_name(q),
			 unit, pmm_units_list(q, list, sizeof list));
		return -1;
	}
	if (!isfinite(v * f)) {  /* 1e308 km: finite number, infinite in SI */
		snprintf(msg, msgsize, "'%s' is out of range in SI units", text);
		return -1;
	}
	*si = v * f;
	return 0;
}

int pmm_cfg_flag(const char *text, int *out, char *msg, size_t msgsize)
{
	static const char *const yes[] = {"yes", "true", "on", "1"};
	static const char *const no[] = {"no", "false", "off", "0"};
	for (int i = 0; i < 4; i++) {
		if (!strcasecmp(text, yes[i])) {
			*out = 1;
			return 0;
		}
		if (!strcasecmp(text, no[i])) {
			*out = 0;
			return 0;
		}
	}
	snprintf(msg, msgsize, "expected yes or no, found '%s'", text);
	return -1;
}
