/* What a campaign read without error must hold (shared by the campaign and
 * runs-list harnesses): the particulars and every run's values finite and in
 * the ranges docs/campaign-format.md states, so that no later stage divides
 * by a zero length or carries an infinity into a derivative. */
#ifndef PMM_FUZZ_CAMPAIGN_CHECK_H
#define PMM_FUZZ_CAMPAIGN_CHECK_H

#include "fuzz_common.h"

#include <pmm/campaign.h>

#include <math.h>
#include <string.h>

static inline int fuzz_positive(double x)
{
	return isfinite(x) && x > 0;
}

static inline void fuzz_check_campaign(const pmm_campaign *c)
{
	const pmm_ship *s = &c->ship;
	FUZZ_ASSERT(fuzz_positive(s->lpp) && fuzz_positive(s->beam) && fuzz_positive(s->draught),
		    "dimensions %g %g %g", s->lpp, s->beam, s->draught);
	FUZZ_ASSERT(fuzz_positive(s->mass), "mass %g", s->mass);
	FUZZ_ASSERT(fuzz_positive(s->iz), "iz %g", s->iz);
	FUZZ_ASSERT(isfinite(s->xg) && isfinite(s->kzz), "xg %g kzz %g", s->xg, s->kzz);
	FUZZ_ASSERT(fuzz_positive(s->rho) && fuzz_positive(s->scale), "rho %g scale %g", s->rho,
		    s->scale);
	for (int i = 0; i < PMM_CH_COUNT; i++)
		FUZZ_ASSERT(isfinite(c->channel[i].factor) && c->channel[i].factor != 0,
			    "channel %d factor %g", i, c->channel[i].factor);
	const pmm_analysis_opts *a = &c->analysis;
	FUZZ_ASSERT(a->harmonics >= 1 && a->harmonics <= 8, "harmonics %d", a->harmonics);
	FUZZ_ASSERT(isfinite(a->skip_periods) && isfinite(a->frequency_search) &&
			    isfinite(a->max_frequency_error) && isfinite(a->min_snr) &&
			    isfinite(a->max_higher_share) && isfinite(a->max_step_ratio) &&
			    isfinite(a->steady_skip) && isfinite(a->max_trend) &&
			    isfinite(a->static_sway_tol) && isfinite(a->static_yaw_tol),
		    "an analysis setting is not finite");
	FUZZ_ASSERT(c->nrun > 0 && c->run, "no runs");
	for (size_t i = 0; i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		FUZZ_ASSERT(pmm_mode_find(r->mode) != NULL, "mode %d is not in the mode table", r->mode);
		FUZZ_ASSERT(memchr(r->file, '\0', sizeof r->file), "file not terminated");
		/* a run has a log, or is a steady-force table row (steady, all
		 * three forces given, finite, and sds not negative) */
		FUZZ_ASSERT(r->file[0] || pmm_run_is_table(r), "run %s: neither a file nor forces", r->id);
		if (pmm_run_is_table(r)) {
			const pmm_run_table *t = &r->table;
			FUZZ_ASSERT(!pmm_mode_is_dynamic(r->mode) && t->given == 7, "run %s: table of mode %c, forces %u",
				    r->id, r->mode, t->given);
			for (int k = 0; k < 3; k++)
				FUZZ_ASSERT(isfinite(t->force[k]) && (!((t->sd_given >> k) & 1) || (isfinite(t->sd[k]) &&
													t->sd[k] >= 0)),
					    "run %s: table force %d %g sd %g", r->id, k, t->force[k], t->sd[k]);
		}
		FUZZ_ASSERT(memchr(r->id, '\0', sizeof r->id), "id not terminated");
		FUZZ_ASSERT(isfinite(r->h_T) && r->h_T > 1, "h_T %g", r->h_T);
		FUZZ_ASSERT(fuzz_positive(r->speed), "speed %g", r->speed);
		/* NaN marks a nominal value not given (an amplitude, a static
		 * run's frequency); an infinity is never a value. */
		FUZZ_ASSERT(isfinite(r->drift) && isfinite(r->rudder) && isfinite(r->eta),
			    "run %s: drift %g rudder %g eta %g", r->id, r->drift, r->rudder, r->eta);
		FUZZ_ASSERT(!isinf(r->sway_amplitude) && !isinf(r->yaw_amplitude) &&
				    !isinf(r->surge_amplitude) && !isinf(r->omega),
			    "run %s: an infinite amplitude or frequency", r->id);
		FUZZ_ASSERT(!pmm_mode_is_dynamic(r->mode) || r->omega > 0, "omega %g", r->omega);
		for (size_t k = 0; k < i; k++)
			FUZZ_ASSERT(strcmp(c->run[k].id, r->id) != 0, "run id %s twice", r->id);
		/* every run in one test condition (pmm/condition.h) */
		FUZZ_ASSERT(r->cond < c->ncond, "run %s: condition %zu of %zu", r->id, r->cond, c->ncond);
		FUZZ_ASSERT(!isinf(r->propeller_rate), "run %s: propeller_rate %g", r->id, r->propeller_rate);
	}
	FUZZ_ASSERT(c->conditions.speed_tolerance > 0 && c->conditions.speed_tolerance < 0.5 &&
			    c->conditions.group_tolerance > 0 && c->conditions.group_tolerance < 0.5,
		    "tolerances %g %g", c->conditions.speed_tolerance, c->conditions.group_tolerance);
	for (size_t k = 0; k < c->ncond; k++) {
		const pmm_test_condition *t = &c->cond[k];
		FUZZ_ASSERT(isfinite(t->h_T) && t->h_T > 1 && fuzz_positive(t->speed) && isfinite(t->Fn),
			    "condition %zu: h_T %g speed %g Fn %g", k, t->h_T, t->speed, t->Fn);
		FUZZ_ASSERT(isnan(t->propeller_rate) || fuzz_positive(t->propeller_rate),
			    "condition %zu: propeller_rate %g", k, t->propeller_rate);
		FUZZ_ASSERT(!t->pool || !isnan(t->propeller_rate), "condition %zu pooled without n0", k);
	}
}

/* Reads the campaign ini, checks what the read gives (fuzz_read_ok, then
 * fuzz_check_campaign) and frees it. */
static inline void fuzz_read_campaign(const char *ini)
{
	pmm_campaign *c = NULL;
	pmm_error err = {0};
	int st = pmm_campaign_read(ini, &c, &err);
	if (fuzz_read_ok(st, &err, c))
		fuzz_check_campaign(c);
	pmm_campaign_free(c);
}

#endif
