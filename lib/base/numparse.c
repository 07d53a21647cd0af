/* A fast, exact decimal-to-double parser for the numbers of PMM logs.
 *
 * Number parsing is what limits CSV ingest (strtod is locale-aware and slow).
 * Most logged numbers have at most 19 significant digits and a small decimal
 * exponent; then the value is m * 10^e with m < 2^53 and |e| <= 22, where both
 * factors are exact doubles and one IEEE multiplication or division gives the
 * correctly rounded result (Clinger's fast path). Everything else falls back
 * to strtod on a NUL-terminated copy, so the result is always correctly
 * rounded. NaN, Inf and hexadecimal forms are refused: a log holding them is
 * damaged, and silently accepting them would poison every fit downstream. */
#include <pmm/number.h>

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_exact[23] = {
	1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static int is_blank(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

static int parse_slow(const char *s, size_t len, char dec, double *out)
{
	char buf[128];
	if (len >= sizeof buf)
		return -1;
	memcpy(buf, s, len);
	buf[len] = '\0';
	if (dec != '.') {
		char *d = memchr(buf, dec, len);
		if (d)
			*d = '.';
		else if (memchr(buf, '.', len))
			return -1;  /* a point where the decimal mark is a comma */
	}
	char *end;
	errno = 0;
	double v = strtod(buf, &end);
	/* underflow to a denormal or zero is accepted; overflow is not */
	if (end == buf || *end != '\0' || !isfinite(v) ||
	    (errno == ERANGE && fabs(v) >= 1.0))
		return -1;
	*out = v;
	return 0;
}

/* Scans a number starting at p (no leading blanks) and returns the position
 * just after it, or NULL when p does not start a number of the accepted form.
 * *out receives the value. The fast path needs no NUL terminator. */
const char *pmm_number_scan(const char *p, const char *end, double *out)
{
	return pmm_number_scan_dec(p, end, '.', out);
}

/* The decimal mark is a parameter so that European exports (decimal = ,)
 * take the same fast path; the strtod fallback sees a copy with a point. */
const char *pmm_number_scan_dec(const char *p, const char *end, char dec, double *out)
{
	const char *s = p;
	int neg = 0;
	if (p < end && (*p == '+' || *p == '-')) {
		neg = (*p == '-');
		p++;
	}
	/* All digits go into m; more than 19 of them (counting leading zeros)
	 * could overflow it, and such numbers take the strtod path. */
	uint64_t m = 0;
	const char *q = p;
	for (unsigned d; p < end && (d = (unsigned)(*p - '0')) < 10; p++)
		m = m * 10 + d;
	long ndig = p - q;
	int exp10 = 0;
	if (p < end && *p == dec) {
		const char *f = ++p;
		for (unsigned d; p < end && (d = (unsigned)(*p - '0')) < 10; p++)
			m = m * 10 + d;
		exp10 = (int)-(p - f);
		ndig += p - f;
	}
	if (ndig == 0)
		return NULL;
	if (p < end && (*p == 'e' || *p == 'E')) {
		p++;
		int eneg = 0;
		if (p < end && (*p == '+' || *p == '-')) {
			eneg = (*p == '-');
			p++;
		}
		if (p >= end || (unsigned)(*p - '0') >= 10)
			return NULL;
		int e = 0;
		for (; p < end && (unsigned)(*p - '0') < 10; p++)
			if (e < 100000)
				e = e * 10 + (*p - '0');
		exp10 += eneg ? -e : e;
	}
	if (ndig > 19)
		return parse_slow(s, (size_t)(p - s), dec, out) == 0 ? p : NULL;
	if (m == 0) {
		*out = neg ? -0.0 : 0.0;
		return p;
	}
	if (m <= (UINT64_C(1) << 53) && exp10 >= -22 && exp10 <= 22) {
		double v = (double)m;
		v = exp10 < 0 ? v / pow10_exact[-exp10] : v * pow10_exact[exp10];
		*out = neg ? -v : v;
		return p;
	}
	return parse_slow(s, (size_t)(p - s), dec, out) == 0 ? p : NULL;
}

int pmm_number_parse(const char *s, size_t len, double *out)
{
	return pmm_number_parse_dec(s, len, '.', out);
}

int pmm_number_parse_dec(const char *s, size_t len, char dec, double *out)
{
	const char *end = s + len;
	while (s < end && is_blank(*s))
		s++;
	while (end > s && is_blank(end[-1]))
		end--;
	if (s == end)
		return -1;
	const char *p = pmm_number_scan_dec(s, end, dec, out);
	return p == end ? 0 : -1;
}
