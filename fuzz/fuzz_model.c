/* libFuzzer harness of the model file reader (lib/model_io.c): the input is
 * a model file. A model read without error must hold finite coefficients
 * (NaN only for absent standard errors and t ratios), compile, evaluate to
 * finite forces at the zero state, and round-trip as docs/model-file.md
 * promises: write then read gives the same numbers, and write-read-write
 * gives the same text. */
#include "fuzz_common.h"

#include <pmm/model.h>

#include <math.h>
#include <string.h>

static char *slurp(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	FUZZ_ASSERT(f != NULL, "cannot reopen %s", path);
	char *buf = NULL;
	size_t cap = 0, len = 0, got;
	do {
		if (len == cap) {
			cap = cap ? 2 * cap : 4096;
			buf = realloc(buf, cap);
			FUZZ_ASSERT(buf != NULL, "out of memory");
		}
		got = fread(buf + len, 1, cap - len, f);
		len += got;
	} while (got > 0);
	fclose(f);
	*n = len;
	return buf;
}

static void check_model(const pmm_model *m)
{
	for (size_t i = 0; i < pmm_model_condition_count(m); i++) {
		const pmm_condition *c = pmm_model_condition(m, i);
		FUZZ_ASSERT(isfinite(c->h_T) && c->h_T > 0 && isfinite(c->Fn) && c->Fn >= 0,
			    "condition key %g %g", c->h_T, c->Fn);
		for (int k = 0; k < PMM_MASS_COUNT; k++)
			FUZZ_ASSERT(isfinite(c->mass[k].value), "mass %d %g", k, c->mass[k].value);
		for (int e = 0; e < PMM_EQ_COUNT; e++)
			for (size_t j = 0; j < c->ncoef[e]; j++)
				FUZZ_ASSERT(isfinite(c->coef[e][j].value), "coefficient %g",
					    c->coef[e][j].value);
		pmm_model_compiled *mc = NULL;
		int st = pmm_model_compile(m, i, PMM_MODEL_NO_OVERLAY, &mc);
		FUZZ_ASSERT(st == PMM_OK || st == PMM_ERANGE, "compile: %d", st);
		if (st == PMM_OK) {
			const pmm_state zero = {0};
			double f[PMM_EQ_COUNT];
			pmm_model_eval(mc, &zero, f);
			for (int e = 0; e < PMM_EQ_COUNT; e++)
				FUZZ_ASSERT(isfinite(f[e]), "force %d at the zero state: %g", e, f[e]);
		}
		pmm_model_compiled_free(mc);
	}
	size_t count = 0;
	pmm_model_issue issues[4];
	FUZZ_ASSERT(pmm_model_check(m, issues, 4, &count) == PMM_OK, "check failed");
}

static int same(double a, double b)
{
	return (isnan(a) && isnan(b)) || memcmp(&a, &b, sizeof a) == 0;
}

static void check_same(const pmm_model *a, const pmm_model *b)
{
	FUZZ_ASSERT(pmm_model_condition_count(a) == pmm_model_condition_count(b), "conditions");
	for (size_t i = 0; i < pmm_model_condition_count(a); i++) {
		const pmm_condition *x = pmm_model_condition(a, i), *y = pmm_model_condition(b, i);
		FUZZ_ASSERT(same(x->h_T, y->h_T) && same(x->Fn, y->Fn) && x->regime == y->regime,
			    "condition %zu key", i);
		FUZZ_ASSERT(same(x->speed.value, y->speed.value), "U0 of %zu", i);
		for (int k = 0; k < PMM_MASS_COUNT; k++)
			FUZZ_ASSERT(same(x->mass[k].value, y->mass[k].value), "mass %d", k);
		for (int e = 0; e < PMM_EQ_COUNT; e++) {
			FUZZ_ASSERT(x->ncoef[e] == y->ncoef[e], "terms of equation %d", e);
			for (size_t j = 0; j < x->ncoef[e]; j++) {
				const pmm_coef *p = &x->coef[e][j], *q = &y->coef[e][j];
				FUZZ_ASSERT(pmm_term_equal(&p->term, &q->term), "term %zu", j);
				FUZZ_ASSERT(same(p->value, q->value) && same(p->se, q->se) &&
						    same(p->t, q->t) && p->source == q->source,
					    "coefficient %zu of equation %d: %.17g vs %.17g", j, e,
					    p->value, q->value);
			}
		}
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_file(0, "model.csv", data, size);
	pmm_model *m = NULL, *back = NULL;
	pmm_error err = {0};
	int st = pmm_model_read(path, &m, &err);
	if (!fuzz_read_ok(st, &err, m))
		return 0;
	check_model(m);
	char out1[600], out2[600];
	snprintf(out1, sizeof out1, "%s/written1.csv", fuzz_dir());
	snprintf(out2, sizeof out2, "%s/written2.csv", fuzz_dir());
	FUZZ_ASSERT(pmm_model_write(m, out1, &err) == PMM_OK, "write: %s", err.text);
	st = pmm_model_read(out1, &back, &err);
	FUZZ_ASSERT(st == PMM_OK, "the written model does not read back: %ld:%ld: %s", err.line,
		    err.column, err.text);
	check_same(m, back);
	FUZZ_ASSERT(pmm_model_write(back, out2, &err) == PMM_OK, "write: %s", err.text);
	size_t n1, n2;
	char *t1 = slurp(out1, &n1), *t2 = slurp(out2, &n2);
	FUZZ_ASSERT(n1 == n2 && memcmp(t1, t2, n1) == 0, "write-read-write changed the text");
	free(t1);
	free(t2);
	pmm_model_free(back);
	pmm_model_free(m);
	return 0;
}
