/* Interpolation of a model between tested depths, linear in T/h. */
#include <pmm/interp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const pmm_coef *find(const pmm_condition *c, int eq, const pmm_term *t)
{
	for (size_t j = 0; j < c->ncoef[eq]; j++)
		if (pmm_term_equal(&c->coef[eq][j].term, t))
			return &c->coef[eq][j];
	return NULL;
}

/* value at weight w of b (1 - w of a); exact copies at w = 0 and 1 */
static double lerp(double a, double b, double w)
{
	return w == 0.0 ? a : w == 1.0 ? b : a + w * (b - a);
}

/* Every term of a and b at weight w; a term missing on one side is zero
 * there. Standard errors survive only for an exact copy (w = 0 or 1). */
static int copy_terms(pmm_model *out, size_t ci, const pmm_condition *a, const pmm_condition *b,
		      double w, const char *note)
{
	for (int eq = 0; eq < PMM_EQ_COUNT; eq++) {
		for (int side = 0; side < 2; side++) {
			const pmm_condition *src = side ? b : a, *other = side ? a : b;
			for (size_t j = 0; j < src->ncoef[eq]; j++) {
				const pmm_coef *c = &src->coef[eq][j];
				const pmm_coef *o = find(other, eq, &c->term);
				if (side && o)
					continue;  /* a term of both was done from a's side */
				double ca = side ? 0.0 : c->value, cb = side ? c->value : (o ? o->value : 0.0);
				int copy = (w == 0.0 && !side) || (w == 1.0 && (side || a == b));
				pmm_coef nc = {.term = c->term, .value = lerp(ca, cb, w),
					       .se = copy ? c->se : NAN, .t = copy ? c->t : NAN,
					       .source = copy ? c->source : PMM_SOURCE_ASSUMED,
					       .note = copy ? c->note : note};
				int st = pmm_model_set_coef(out, ci, eq, &nc);
				if (st != PMM_OK)
					return st;
			}
		}
	}
	return PMM_OK;
}

int pmm_interp_model_add(const pmm_model *m, double h_T, double fn, int regime, pmm_model *r,
			      int *outside, pmm_error *err)
{
	if (!m || !r || !outside || !(h_T > 1.0))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "interpolation needs a model and h/T > 1");
	*outside = 0;
	size_t nc = pmm_model_condition_count(m), idx[256], n = 0;
	for (size_t k = 0; k < nc && n < 256; k++) {
		const pmm_condition *c = pmm_model_condition(m, k);
		if (c->regime == regime && fabs(c->Fn - fn) < 5e-4)
			idx[n++] = k;
	}
	if (n == 0)
		return pmm_error_set(err, PMM_ENOTFOUND, NULL, 0, 0,
				     "no condition at Fn %.4f in the model to interpolate from", fn);
	/* sort by T/h */
	for (size_t i = 1; i < n; i++)
		for (size_t j = i; j > 0 && 1.0 / pmm_model_condition(m, idx[j])->h_T <
						 1.0 / pmm_model_condition(m, idx[j - 1])->h_T; j--) {
			size_t t = idx[j];
			idx[j] = idx[j - 1];
			idx[j - 1] = t;
		}
	const double x = 1.0 / h_T;
	size_t ia = 0, ib = 0;
	double w = 0.0;
	int exact = 0;
	for (size_t i = 0; i < n; i++)
		if (pmm_model_condition(m, idx[i])->h_T == h_T) {
			ia = ib = i;
			exact = 1;
		}
	if (!exact) {
		if (n == 1)
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "one tested depth only (h/T %g): nothing to interpolate to h/T %g",
					     pmm_model_condition(m, idx[0])->h_T, h_T);
		ia = 0;
		while (ia + 2 < n && 1.0 / pmm_model_condition(m, idx[ia + 1])->h_T < x)
			ia++;
		ib = ia + 1;
		double xa = 1.0 / pmm_model_condition(m, idx[ia])->h_T;
		double xb = 1.0 / pmm_model_condition(m, idx[ib])->h_T;
		w = (x - xa) / (xb - xa);
		*outside = (w < 0.0 || w > 1.0);
	}
	const pmm_condition *a = pmm_model_condition(m, idx[ia]), *b = pmm_model_condition(m, idx[ib]);
	char note[160];
	if (exact)
		snprintf(note, sizeof note, "tested condition h/T %g", h_T);
	else
		snprintf(note, sizeof note, "%s in T/h between h/T %g and %g", *outside ? "extrapolated" : "interpolated",
			 a->h_T, b->h_T);
	size_t ci;
	int st = pmm_model_add_condition(r, h_T, a->Fn, regime, &ci);
	if (st == PMM_OK && a->speed.source != PMM_SOURCE_NONE)
		st = pmm_model_set_speed(r, ci, lerp(a->speed.value, b->speed.value, w), a->speed.source,
					 a->speed.note, 0);
	for (int q = 0; st == PMM_OK && q < PMM_MASS_COUNT; q++)
		if (a->mass[q].source != PMM_SOURCE_NONE)
			st = pmm_model_set_mass(r, ci, q, lerp(a->mass[q].value, b->mass[q].value, w),
						a->mass[q].source, a->mass[q].note, 0);
	if (st == PMM_OK)
		st = copy_terms(r, ci, a, b, w, exact ? NULL : note);
	if (st != PMM_OK)
		return pmm_error_set(err, st, NULL, 0, 0, "interpolation failed: %s", pmm_error_string(st));
	return PMM_OK;
}

int pmm_interp_model(const pmm_model *m, double h_T, double fn, int regime, pmm_model **out,
			  int *outside, pmm_error *err)
{
	if (!m || !out || !outside || !(h_T > 1.0))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "interpolation needs a model and h/T > 1");
	*out = NULL;
	*outside = 0;
	pmm_model *r = pmm_model_new();
	if (!r)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	for (int s = 0; s < PMM_SHIP_COUNT; s++) {
		const pmm_quantity *q = pmm_model_ship(m, s);
		if (q && q->source != PMM_SOURCE_NONE)
			pmm_model_set_ship(r, s, q->value, q->source, q->note, 0);
	}
	int st = pmm_interp_model_add(m, h_T, fn, regime, r, outside, err);
	if (st != PMM_OK) {
		pmm_model_free(r);
		return st;
	}
	*out = r;
	return PMM_OK;
}

int pmm_interp_model_depth(const pmm_model *m, double h_T, double fn, pmm_model **out,
				pmm_interp_depth *info, pmm_error *err)
{
	*out = NULL;
	memset(info, 0, sizeof *info);
	/* the first ahead condition's Fn (an astern block may come first) */
	for (size_t k = 0; m && isnan(fn) && k < pmm_model_condition_count(m); k++)
		if (pmm_model_condition(m, k)->regime == PMM_REGIME_AHEAD)
			fn = pmm_model_condition(m, k)->Fn;
	if (isnan(fn))
		fn = 0;
	info->Fn = fn;
	pmm_model *r;
	int st = pmm_interp_model(m, h_T, fn, PMM_REGIME_AHEAD, &r, &info->outside, err);
	if (st != PMM_OK)
		return st;
	for (size_t k = 0; k < pmm_model_condition_count(m); k++) {
		const pmm_condition *ac = pmm_model_condition(m, k);
		if (ac->regime != PMM_REGIME_ASTERN)
			continue;
		pmm_error aerr = {0};
		st = pmm_interp_model_add(m, h_T, ac->Fn, PMM_REGIME_ASTERN, r, &info->astern_outside, &aerr);
		if (st == PMM_ENOTFOUND || st == PMM_EDATA) {
			/* nothing to interpolate from (r is unchanged) */
			info->astern = PMM_INTERP_ASTERN_MISSING;
			snprintf(info->astern_note, sizeof info->astern_note, "%s", aerr.text);
		} else if (st != PMM_OK) {
			pmm_model_free(r);
			if (err)
				*err = aerr;
			return st;
		} else
			info->astern = PMM_INTERP_ASTERN_DONE;
		break;
	}
	*out = r;
	return PMM_OK;
}
