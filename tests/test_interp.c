/* Interpolation between depths (linear in T/h) and the Tables 3-5 printer,
 * on the Esso Osaka reference model (esso-osaka-reading.md): a tested depth is
 * reproduced bit for bit; h/T 2.0 lies between 1.5 and 11.9 by the weight
 * w = (1/2 - 1/1.5) / (1/11.9 - 1/1.5); outside the tested range the result is
 * flagged; the astern block is interpolated beside the ahead condition; the
 * table shows the paper's numbers times 1e5. */
#include "check.h"

#include <pmm/interp.h>
#include <pmm/report.h>
#include <stdlib.h>
#include <string.h>

static const char *MODEL = "testdata/esso-osaka/models/esso-osaka-exchanged.csv";

static double coef(const pmm_model *m, size_t cond, int eq, const char *term)
{
	double v = NAN;
	pmm_model_get(m, cond, eq, term, &v);
	return v;
}

int main(void)
{
	pmm_model *m = NULL, *r = NULL;
	pmm_error e = {0};
	int st = pmm_model_read(MODEL, &m, &e);
	CHECK(st == PMM_OK, "read %s: %s", MODEL, e.text);
	if (st != PMM_OK)
		return CHECK_DONE();
	int outside = -1;
	size_t k15;
	CHECK(pmm_model_find(m, 1.5, 0.0655, PMM_REGIME_AHEAD, 1e-6, &k15) == PMM_OK, "h/T 1.5 present");

	/* exact at a tested depth */
	st = pmm_interp_model(m, 1.5, 0.0655, PMM_REGIME_AHEAD, &r, &outside, &e);
	CHECK(st == PMM_OK && outside == 0, "interpolate at 1.5: %s", e.text);
	if (st == PMM_OK) {
		const pmm_condition *a = pmm_model_condition(m, k15), *b = pmm_model_condition(r, 0);
		for (int eq = 0; eq < 3; eq++) {
			CHECK(a->ncoef[eq] == b->ncoef[eq], "eq %d: %zu vs %zu terms", eq, a->ncoef[eq], b->ncoef[eq]);
			for (size_t j = 0; j < a->ncoef[eq]; j++) {
				double v = NAN;
				char name[64];
				pmm_term_string(&a->coef[eq][j].term, name, sizeof name);
				pmm_model_get(r, 0, eq, name, &v);
				CHECK(memcmp(&v, &a->coef[eq][j].value, sizeof v) == 0, "eq %d %s: %.17g vs %.17g", eq,
				      name, v, a->coef[eq][j].value);
			}
		}
		CHECK(b->mass[PMM_MASS_M].value == a->mass[PMM_MASS_M].value, "m'");
	}
	pmm_model_free(r);

	/* between 1.5 and 11.9 */
	st = pmm_interp_model(m, 2.0, 0.0655, PMM_REGIME_AHEAD, &r, &outside, &e);
	CHECK(st == PMM_OK && outside == 0, "interpolate at 2.0: %s", e.text);
	if (st == PMM_OK) {
		double w = (0.5 - 1 / 1.5) / (1 / 11.9 - 1 / 1.5);
		CHECK_REL(coef(r, 0, PMM_EQ_Y, "v"), -3275e-5 + w * (-2090e-5 + 3275e-5), 1e-12);
		CHECK_REL(coef(r, 0, PMM_EQ_N, "r"), -347.9e-5 + w * (-338.5e-5 + 347.9e-5), 1e-12);
		CHECK(r && pmm_model_condition(r, 0)->h_T == 2.0, "condition h/T");
	}
	pmm_model_free(r);

	/* outside: shallower than 1.2 and deeper than 11.9 */
	st = pmm_interp_model(m, 1.1, 0.0655, PMM_REGIME_AHEAD, &r, &outside, &e);
	CHECK(st == PMM_OK && outside == 1, "h/T 1.1 flagged outside (%d)", outside);
	pmm_model_free(r);
	st = pmm_interp_model(m, 30, 0.0655, PMM_REGIME_AHEAD, &r, &outside, &e);
	CHECK(st == PMM_OK && outside == 1, "h/T 30 flagged outside (%d)", outside);
	pmm_model_free(r);
	st = pmm_interp_model(m, 2.0, 0.2, PMM_REGIME_AHEAD, &r, &outside, &e);
	CHECK(st == PMM_ENOTFOUND, "no condition at Fn 0.2: %d", st);

	/* the astern block (Table 3's second X block, Fn 0.0319) added beside
	 * the ahead condition: X'eta = 90 at h/T 1.5 and 138 at 11.9 */
	st = pmm_interp_model(m, 2.0, 0.0655, PMM_REGIME_AHEAD, &r, &outside, &e);
	int aout = -1;
	if (st == PMM_OK)
		st = pmm_interp_model_add(m, 2.0, 0.0319, PMM_REGIME_ASTERN, r, &aout, &e);
	CHECK(st == PMM_OK && aout == 0 && pmm_model_condition_count(r) == 2, "astern at 2.0: %s", e.text);
	if (st == PMM_OK) {
		double w = (0.5 - 1 / 1.5) / (1 / 11.9 - 1 / 1.5);
		const pmm_condition *ac = pmm_model_condition(r, 1);
		CHECK(ac->regime == PMM_REGIME_ASTERN && ac->h_T == 2.0 && ac->ncoef[PMM_EQ_X] == 3 &&
			      ac->ncoef[PMM_EQ_Y] == 0,
		      "astern condition: regime %d, %zu X terms", ac->regime, ac->ncoef[PMM_EQ_X]);
		CHECK_REL(coef(r, 1, PMM_EQ_X, "n"), 90e-5 + w * (138e-5 - 90e-5), 1e-12);
		CHECK_REL(coef(r, 0, PMM_EQ_X, "n"), -21.7e-5 + w * (-22.2e-5 - -21.7e-5), 1e-12);
		size_t ahead, astern;
		CHECK(pmm_model_find(r, 2.0, 0.0655, PMM_REGIME_AHEAD, 1e-6, &ahead) == PMM_OK &&
			      pmm_model_find(r, 2.0, 0.0319, PMM_REGIME_ASTERN, 1e-6, &astern) == PMM_OK,
		      "both found by key");
	}
	pmm_model_free(r);
	r = pmm_model_new();
	st = pmm_interp_model_add(m, 2.0, 0.2, PMM_REGIME_ASTERN, r, &aout, &e);
	CHECK(st == PMM_ENOTFOUND && pmm_model_condition_count(r) == 0, "no astern at Fn 0.2: %d", st);
	pmm_model_free(r);

	/* Table 4 (Y) as text: Y'v at h/T 11.9 prints -2090.0 */
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	pmm_report_opts o;
	pmm_report_default(&o);
	st = pmm_report_coefficients(f, m, PMM_EQ_Y, PMM_TABLE_VALUES, &o);
	fclose(f);
	CHECK(st == PMM_OK, "table");
	CHECK(buf && strstr(buf, "Table 4") && strstr(buf, "-2090.0") && strstr(buf, "1843.8") &&
	      strstr(buf, "-47923.0"), "table 4 content:\n%s", buf ? buf : "");
	free(buf);
	pmm_model_free(m);
	return CHECK_DONE();
}
