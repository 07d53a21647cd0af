/* pmm/interp.h: a model for a water depth between the tested ones, by
 * interpolating every coefficient and mass property linearly in T/h (the
 * reciprocal depth ratio: deep water is T/h -> 0, and shallow-water effects
 * grow roughly with T/h, so deep and shallow conditions interpolate evenly).
 * A term absent from one bracketing condition counts as zero there (it was not
 * significant). Outside the tested range the two nearest conditions are
 * extrapolated linearly, and *outside says so: the caller must warn. */
#ifndef PMM_INTERP_H
#define PMM_INTERP_H

#include <pmm/model.h>

/* Builds a new model (caller frees) with one condition at h/T = h_T, from
 * the conditions of m with the same regime and a Froude number within 5e-4
 * of fn. A tested h/T is reproduced exactly. Returns PMM_OK, PMM_ENOTFOUND
 * (no condition at that Fn and regime), PMM_EDATA (one condition only and
 * h_T is not it), PMM_EINVAL, PMM_ENOMEM. */
int pmm_interp_model(const pmm_model *m, double h_T, double fn, int regime,
			  pmm_model **out, int *outside, pmm_error *err);

/* As pmm_interp_model, but the interpolated condition is added to r
 * (whose ship data the caller set): e.g. the astern block of the same depth
 * after the ahead condition, so that the new model stops as the tested ones
 * do. *outside and the codes as above. PMM_ENOTFOUND and PMM_EDATA (nothing
 * to interpolate from) leave r unchanged; after any other failure r may hold
 * part of the new condition: discard it. */
int pmm_interp_model_add(const pmm_model *m, double h_T, double fn, int regime, pmm_model *r,
			      int *outside, pmm_error *err);

/* What became of the astern block in pmm_interp_model_depth. */
enum pmm_interp_astern {
	PMM_INTERP_ASTERN_NONE = 0,     /* the model has no astern condition */
	PMM_INTERP_ASTERN_DONE,         /* interpolated (or extrapolated: astern_outside) */
	PMM_INTERP_ASTERN_MISSING       /* nothing to interpolate it from: astern_note says why */
};

typedef struct pmm_interp_depth {
	double Fn;                      /* the Froude number of the ahead condition used */
	int outside;                    /* the ahead condition is extrapolated */
	int astern;                     /* enum pmm_interp_astern */
	int astern_outside;             /* the astern block is extrapolated */
	char astern_note[PMM_ERROR_TEXT_MAX];
} pmm_interp_depth;

/* The whole model at another depth, as `pmm table --h-t` gives it: the ahead
 * condition at Froude number fn (NaN: that of the first ahead condition, 0
 * if there is none) interpolated to h/T = h_T, and the astern block of the
 * model's first astern condition after it, so that the new model stops as
 * the tested ones do. *info says what was extrapolated and whether the
 * astern block is missing (not an error: the model then stops without).
 * Returns the codes of pmm_interp_model; on failure *out is NULL. */
int pmm_interp_model_depth(const pmm_model *m, double h_T, double fn, pmm_model **out,
				pmm_interp_depth *info, pmm_error *err);

#endif
