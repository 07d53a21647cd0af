/* Numbers and text fields for data files: the shortest decimal text that
 * reads back to the same double, and CSV quoting. One home for how every CSV
 * that pmm writes spells a number (docs/outputs.md). */
#include <pmm/number.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int round_trips(char *buf, size_t size, double v, int prec)
{
	snprintf(buf, size, "%.*g", prec, v);
	return strtod(buf, NULL) == v;
}

char *pmm_number_text(char *buf, size_t size, double v)
{
	if (!buf || size == 0)
		return buf;
	if (isnan(v)) {
		buf[0] = '\0';
		return buf;
	}
	if (isinf(v)) {
		snprintf(buf, size, "%s", v > 0 ? "Inf" : "-Inf");
		return buf;
	}
	/* round-tripping is monotone in the precision and 17 digits always do:
	 * computed values mostly need 16 or 17, so try 15 first, then search
	 * below it by bisection only when it round-trips */
	int lo, hi;
	if (!round_trips(buf, size, v, 15)) {
		lo = round_trips(buf, size, v, 16) ? 16 : 17;
		hi = lo;
	} else {
		lo = 1;
		hi = 15;
	}
	while (lo < hi) {
		const int mid = (lo + hi) / 2;
		if (round_trips(buf, size, v, mid))
			hi = mid;
		else
			lo = mid + 1;
	}
	/* %g turns to an exponent once the decimal exponent reaches the
	 * precision (20 at 1 digit is "2e+01"): write whole numbers below 1e17
	 * with all their digits (more digits still round-trip) */
	const int exp10 = v != 0 ? (int)floor(log10(fabs(v))) : 0;
	if (exp10 >= lo && exp10 < 17)
		lo = exp10 + 1;
	snprintf(buf, size, "%.*g", lo, v);
	return buf;
}

int pmm_number_put(FILE *f, double v)
{
	char buf[PMM_REAL_TEXT_MAX];
	return fputs(pmm_number_text(buf, sizeof buf, v), f);
}

int pmm_number_put_field(FILE *f, const char *s)
{
	if (!s)
		s = "";
	const size_t n = strlen(s);
	if (!strpbrk(s, ",\"\r\n") && !(n && (s[0] == ' ' || s[n - 1] == ' ')))
		return fputs(s, f);
	if (fputc('"', f) == EOF)
		return EOF;
	for (const char *p = s; *p; p++)
		if ((*p == '"' && fputc('"', f) == EOF) || fputc(*p, f) == EOF)
			return EOF;
	return fputc('"', f) == EOF ? EOF : 0;
}
