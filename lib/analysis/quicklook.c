/* The quick look from linear PMM theory: Y'v, Y'v., N'v, N'v. from pure
 * sway and Y'r, Y'r., N'r, N'r. from pure yaw, per condition, as slopes
 * through the origin of the harmonic components against the motion
 * amplitudes (docs/harmonics.md derives the signs). With several amplitudes
 * per condition the slope is the least-squares one, so a small nonlinearity
 * shows as a spread rather than as a wrong value from one run. */
#include <pmm/analysis.h>
#include <pmm/condition.h>
#include <pmm/model.h>

#include <math.h>
#include <string.h>

struct acc {
	double sxx, sxy[2];
};

static void add(struct acc *a, double x, double y0, double y1)
{
	a->sxx += x * x;
	a->sxy[0] += x * y0;
	a->sxy[1] += x * y1;
}

static double slope(const struct acc *a, int j, double sign)
{
	return a->sxx > 0 ? sign * a->sxy[j] / a->sxx : NAN;
}

static size_t condition_index(pmm_linear *lin, size_t *nlin, size_t maxlin, const pmm_run_result *r)
{
	double h, f;
	pmm_condition_of_run(r, &h, &f);
	for (size_t i = 0; i < *nlin; i++)
		if (lin[i].h_T == h && lin[i].Fn == f)
			return i;
	if (*nlin == maxlin)
		return (size_t)-1;
	pmm_linear *l = &lin[(*nlin)++];
	memset(l, 0, sizeof *l);
	l->h_T = h;
	l->Fn = f;
	return *nlin - 1;
}

int pmm_analysis_quicklook(const pmm_run_result *res, size_t n, pmm_linear *lin, size_t maxlin,
			 size_t *nlin)
{
	if (!res || !lin || !nlin)
		return PMM_EINVAL;
	*nlin = 0;
	enum { MAXC = 64 };
	struct acc sv[MAXC], sa[MAXC], rv[MAXC], ra[MAXC];
	memset(sv, 0, sizeof sv);
	memset(sa, 0, sizeof sa);
	memset(rv, 0, sizeof rv);
	memset(ra, 0, sizeof ra);
	if (maxlin > MAXC)
		maxlin = MAXC;
	for (size_t i = 0; i < n; i++) {
		const pmm_run_result *r = &res[i];
		const unsigned mo = pmm_mode_motion(r->mode);
		int sway = mo == PMM_MOTION_SWAY;
		int yaw = mo == PMM_MOTION_YAW && fabs(r->beta) < 1e-3;
		if ((!sway && !yaw) || r->flags)
			continue;
		size_t k = condition_index(lin, nlin, maxlin, r);
		if (k == (size_t)-1)
			return PMM_ERANGE;
		lin[k].inertia_included |= r->inertia_included;
		if (sway) {
			add(&sv[k], r->v_amp, r->Y.out, r->N.out);
			add(&sa[k], r->vdot_amp, r->Y.in, r->N.in);
			lin[k].nsway++;
		} else {
			add(&rv[k], r->r_amp, r->Y.out, r->N.out);
			add(&ra[k], r->rdot_amp, r->Y.in, r->N.in);
			lin[k].nyaw++;
		}
	}
	for (size_t k = 0; k < *nlin; k++) {
		pmm_linear *l = &lin[k];
		l->yv = slope(&sv[k], 0, 1);
		l->nv = slope(&sv[k], 1, 1);
		l->yvd = slope(&sa[k], 0, -1);
		l->nvd = slope(&sa[k], 1, -1);
		l->yr = slope(&rv[k], 0, -1);
		l->nr = slope(&rv[k], 1, -1);
		l->yrd = slope(&ra[k], 0, -1);
		l->nrd = slope(&ra[k], 1, -1);
	}
	return PMM_OK;
}
