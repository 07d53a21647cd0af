/* The test-condition rules (include/pmm/condition.h): which condition each
 * run belongs to (named, or grouped by depth and nominal speed), the key
 * (h/T, Fn of U0) the fits group results by, the check of a run's measured
 * speed against its nominal, and eta = (n/n0)(U0/U) for runs pooled into a
 * condition with a propeller rate; a condition is astern when all its
 * unflagged runs have the propeller reversed. */
#include <pmm/condition.h>
#include "campaign_conditions.h"
#include <pmm/model.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int pmm_run_condition_apply(const pmm_campaign *c, const pmm_run *r, pmm_run_result *res,
			    int check_speed, pmm_error *err)
{
	if (!c || !r || !res)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	if (isnan(res->prop_rate))
		res->prop_rate = r->propeller_rate;
	if (r->cond >= c->ncond)
		return PMM_OK;  /* a run the reader did not see: keyed on its own values */
	const pmm_test_condition *t = &c->cond[r->cond];
	res->cond = r->cond;
	res->cond_h_t = pmm_condition_key_depth(t->h_T);
	res->cond_fn = t->Fn;
	char label[200];
	const double stol = c->conditions.speed_tolerance;
	if (check_speed && r->speed > 0 && !pmm_condition_near_speed(res->U, r->speed, stol))
		return pmm_error_set(err, PMM_EDATA, r->file, 0, 0,
				     "run '%s' (condition %s): mean carriage speed %.6g m/s, nominal %.6g m/s: "
				     "they differ by %.3g %% (speed_tolerance %g %%); check the unit of the speed "
				     "channel ([channels] speed = COLUMN UNIT, or the log's header unit) and the "
				     "run's nominal speed", r->id, pmm_campaign_condition_label(c, res->cond_h_t, t->Fn, label, sizeof label),
				     res->U, r->speed, 100 * fabs(res->U / r->speed - 1), 100 * stol);
	const double n = res->prop_rate;
	if (!isnan(t->propeller_rate) && isfinite(n)) {
		res->eta = n / t->propeller_rate * (t->speed / res->U);
	} else if (t->pool && !r->eta_given && !pmm_condition_near_speed(r->speed, t->speed, c->conditions.group_tolerance)) {
		return pmm_error_set(err, PMM_EDATA, r->source, r->line, 0,
				     "run '%s' at %g m/s is pooled into condition %s (U0 %g m/s): its eta = "
				     "(n/n0)(U0/U) needs its propeller rate: give propeller_rate in its row or "
				     "log a propeller channel (or its measured eta)", r->id, r->speed,
				     pmm_campaign_condition_label(c, res->cond_h_t, t->Fn, label, sizeof label), t->speed);
	}
	return PMM_OK;
}

void pmm_condition_of_run(const pmm_run_result *r, double *h_T, double *fn)
{
	if (r->cond_fn > 0) {
		*h_T = r->cond_h_t;
		*fn = r->cond_fn;
		return;
	}
	*h_T = round(r->h_T * 100) / 100;
	*fn = round(r->Fn * 1e4) / 1e4;
}

int pmm_condition_has_run(const pmm_run_result *r, double h_T, double fn)
{
	if (r->cond_fn > 0)
		return fabs(r->cond_h_t - h_T) < 0.005 && fabs(r->cond_fn - fn) < 5e-5;
	return fabs(r->h_T - h_T) < 0.005 && fabs(r->Fn - fn) < 5e-4;
}

int pmm_condition_regime(const pmm_run_result *res, size_t n, double h_T, double fn)
{
	size_t used = 0;
	for (size_t i = 0; i < n; i++) {
		if (res[i].flags || !pmm_condition_has_run(&res[i], h_T, fn))
			continue;
		if (!(res[i].eta < 0))
			return PMM_REGIME_AHEAD;
		used++;
	}
	return used ? PMM_REGIME_ASTERN : PMM_REGIME_AHEAD;
}
