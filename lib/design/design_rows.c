/* The regression rows of a condition's analysed runs: which runs, which kind
 * of rows, how many harmonics. One home for the rule, so that pmm fit and
 * the campaign fit build the same rows from the same runs. */
#include <pmm/condition.h>
#include <pmm/design.h>
#include <pmm/mode.h>

#include "names.h"

#include <string.h>

static const char *const rows_kind_names[PMM_ROWS_KIND_COUNT] = {
	[PMM_ROWS_HARMONIC] = "harmonic", [PMM_ROWS_REBUILT] = "rebuilt", [PMM_ROWS_SAMPLES] = "samples"};
PMM_NAME_PAIR(pmm_design_rows_kind_parse, pmm_design_rows_kind_name, rows_kind_names, PMM_ROWS_KIND_COUNT)

void pmm_design_rows_default(pmm_rows_opts *o)
{
	memset(o, 0, sizeof *o);
	o->kind = PMM_ROWS_HARMONIC;
	o->K = 1;
	o->npp = 32;
	o->steady = o->dynamic = 1;
}

static const pmm_fourier *force_fit(const pmm_run_result *r, int eq)
{
	return eq == PMM_EQ_X ? &r->fx : eq == PMM_EQ_Y ? &r->fy : &r->fn_;
}

int pmm_design_add_runs(pmm_design *d, const pmm_campaign *c, const pmm_run_result *res, size_t nres,
			double h_T, double fn, const pmm_rows_opts *o, size_t *nruns, int *K_used,
			pmm_error *err)
{
	if (nruns)
		*nruns = 0;
	if (K_used)
		*K_used = 0;
	if (!d || !o || (nres && !res))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "rows: no design, options or runs");
	if (o->K < 1 || (o->kind == PMM_ROWS_REBUILT && o->npp < 1))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "rows: %d harmonics and %d instants per cycle (need at least 1 each)", o->K,
				     o->npp);
	if (o->kind == PMM_ROWS_SAMPLES && !c)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "rows: logged-sample rows need the campaign");
	int kmin = 0;
	for (size_t i = 0; i < nres; i++) {
		const pmm_run_result *r = &res[i], *m = o->member ? &o->member[i] : r;
		if (m->flags || !pmm_condition_has_run(m, h_T, fn) || (o->modes && !strchr(o->modes, r->mode)))
			continue;
		/* the row builder of the run's mode (pmm/mode.h) */
		const pmm_mode_desc *md = pmm_mode_find(r->mode);
		if (!md || (md->rows != PMM_MODE_ROWS_STEADY && md->rows != PMM_MODE_ROWS_CYCLE))
			return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "rows: run '%s' has mode '%c', which has no "
					     "row builder", r->id, r->mode);
		const int dyn = md->rows == PMM_MODE_ROWS_CYCLE;
		if (dyn ? !o->dynamic : !o->steady)
			continue;
		int st = PMM_OK;
		if (!dyn) {
			st = pmm_design_add_steady(d, r, (int)i);
		} else if (o->kind == PMM_ROWS_SAMPLES) {
			const pmm_run *run = pmm_campaign_find_run(c, r->id);
			pmm_run_result again;
			if (!run)
				return pmm_error_set(err, PMM_EINVAL, c->path, 0, 0, "rows: run '%s' is not in the campaign",
						     r->id);
			if ((st = pmm_design_add_samples(d, c, run, (int)i, &again, err)) != PMM_OK)
				return st;
		} else {
			int K = o->K < force_fit(r, d->eq)->K ? o->K : force_fit(r, d->eq)->K;
			if (K < 1)
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0, "rows: run '%s' has no fitted harmonics",
						     r->id);
			if (kmin == 0 || K < kmin)
				kmin = K;
			st = o->kind == PMM_ROWS_HARMONIC ? pmm_design_add_harmonic(d, r, (int)i, K, 1)
							  : pmm_design_add_rebuilt(d, r, (int)i, K, o->npp);
		}
		if (st != PMM_OK)
			return pmm_error_set(err, st, NULL, 0, 0, "rows of run '%s': %s", r->id, pmm_error_string(st));
		if (nruns)
			(*nruns)++;
	}
	if (K_used)
		*K_used = kmin;
	return PMM_OK;
}
