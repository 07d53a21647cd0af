/* Numbers in data files (pmm_number_text, docs/outputs.md): the shortest
 * decimal text that strtod reads back to the same double. Checked against
 * strtod itself on fixed cases and on 200000 doubles of every magnitude:
 * each text reads back exactly, and the same number with one digit fewer
 * does not (so no shorter %g text exists); CSV quoting by RFC 4180. */
#include "check.h"

#include <pmm/report.h>

#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static void expect(double v, const char *want)
{
	char b[PMM_REAL_TEXT_MAX];
	pmm_number_text(b, sizeof b, v);
	CHECK(!strcmp(b, want), "%.17g gives '%s', expected '%s'", v, b, want);
}

static uint64_t next(uint64_t *s)
{
	*s ^= *s << 13;
	*s ^= *s >> 7;
	*s ^= *s << 17;
	return *s;
}

int main(void)
{
	expect(25, "25");
	expect(20, "20");
	expect(-20, "-20");
	expect(0.1, "0.1");
	expect(1.0 / 3, "0.3333333333333333");
	expect(25 * (3.141592653589793 / 180) * (180 / 3.141592653589793), "25");
	expect(1e-5, "1e-05");
	expect(123456789012.0, "123456789012");
	expect(1e20, "1e+20");
	expect(0, "0");
	expect(NAN, "");
	expect(INFINITY, "Inf");
	expect(-INFINITY, "-Inf");
	expect(DBL_MAX, "1.7976931348623157e+308");
	expect(DBL_MIN, "2.2250738585072014e-308");
	expect(5e-324, "5e-324");  /* the smallest subnormal: one digit reads back */

	uint64_t s = 88172645463325252u;
	long bad_trip = 0, not_shortest = 0;
	for (int i = 0; i < 200000; i++) {
		uint64_t u = next(&s);
		double v;
		memcpy(&v, &u, sizeof v);
		if (!isfinite(v))
			continue;
		if (i % 2)  /* also numbers of few digits, as data has */
			v = (double)(long)(next(&s) % 100000) / (double)(1 + next(&s) % 1000);
		char b[PMM_REAL_TEXT_MAX], c[400];
		pmm_number_text(b, sizeof b, v);
		if (strtod(b, NULL) != v)
			bad_trip++;
		/* whole numbers below 1e17 are written with all their digits */
		if (v == floor(v) && fabs(v) < 1e17)
			continue;
		/* the same with one significant digit fewer must not read back */
		int digits = 0, lead = 1;
		for (const char *p = b; *p && *p != 'e'; p++) {
			if (*p < '0' || *p > '9')
				continue;
			if (*p != '0')
				lead = 0;
			digits += !lead;
		}
		snprintf(c, sizeof c, "%.*g", digits - 1, v);
		if (digits > 1 && strtod(c, NULL) == v)
			not_shortest++;
	}
	CHECK(bad_trip == 0, "%ld of 200000 texts do not read back", bad_trip);
	CHECK(not_shortest == 0, "%ld texts have a shorter one that reads back", not_shortest);

	char buf[64];
	FILE *f = tmpfile();
	CHECK(f != NULL, "tmpfile");
	if (f) {
		pmm_number_put_field(f, "OLS, all terms");
		fputc('|', f);
		pmm_number_put_field(f, "say \"hi\"");
		fputc('|', f);
		pmm_number_put_field(f, "plain");
		rewind(f);
		size_t n = fread(buf, 1, sizeof buf - 1, f);
		buf[n] = '\0';
		CHECK(!strcmp(buf, "\"OLS, all terms\"|\"say \"\"hi\"\"\"|plain"), "quoting: %s", buf);
		fclose(f);
	}
	return CHECK_DONE();
}
