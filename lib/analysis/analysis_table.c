/* The analysis of a steady run given by its means in a steady-force table
 * (docs/campaign-format.md, "Steady-force tables"): the result that the
 * steady analysis (lib/analysis.c) gives for a constant log of the same
 * means, so that every later stage (fit, reports, plots, uncertainty) treats
 * both alike. The table's speed, drift, rudder and eta are the run's
 * measured means; its forces are scaled to the prime system with that speed
 * by the same expressions as a log's window means, and its standard
 * deviations give the standard errors of the means when the sample count is
 * known. */
#include "analysis_table.h"

#include <pmm/condition.h>
#include <pmm/mode.h>

#include <math.h>
#include <stdio.h>

#define G_ACCEL 9.80665

static const int force_channel[3] = {PMM_CH_X, PMM_CH_Y, PMM_CH_N};

/* One component as fill_steady_component of lib/analysis.c fills it for a
 * window of constant samples: no trend, no harmonics; the sd and the
 * standard error of the mean from the table. */
static void table_component(pmm_component *c, double mean, double sd, double samples, double scale)
{
	c->mean = mean * scale;
	c->sd = sd * scale;
	c->se_mean = samples > 0 ? c->sd / sqrt(samples) : 0;
	c->in = c->out = 0;
	c->se_in = c->se_out = 0;
	c->higher_share = 0;
	c->snr = NAN;
	c->snr_estimate = NAN;
	c->trend = 0;
	c->trend_significant = 0;
}

void pmm_steady_turn_inertia(const pmm_campaign *c, const pmm_motion *m, double fr[3])
{
	fr[0] = fr[1] = fr[2] = 0;
	if (!c->remove_inertia)
		return;
	pmm_kin k;
	pmm_kinematics_at(m, 0.0, &k);
	pmm_kinematics_rigid_body(&c->ship, &k, &fr[0], &fr[1], &fr[2]);
}

void pmm_run_inertia_flags(const pmm_campaign *c, int accelerated, pmm_run_result *res)
{
	res->inertia_removed = accelerated ? c->remove_inertia : 0;
	res->inertia_included = accelerated ? c->forces_include_inertia && !c->remove_inertia : 0;
}

int pmm_analyse_table_run(const pmm_campaign *c, const pmm_run *r, const pmm_run_perturbation *p,
			  pmm_run_result *res, pmm_error *err)
{
	const pmm_run_table *t = &r->table;
	const double *gain = p ? p->gain : NULL, *off = p ? p->offset : NULL;
	/* the table's means stand where a log's channels would: a perturbation
	 * of a channel moves them as it moves the channel's samples */
	double U = r->speed, beta = r->drift, delta = r->rudder;
	if (p) {
		U = U * (1 + gain[PMM_CH_SPEED]) + off[PMM_CH_SPEED];
		beta = beta * (1 + gain[PMM_CH_YAW]) + off[PMM_CH_YAW];
		delta = delta * (1 + gain[PMM_CH_RUDDER]) + off[PMM_CH_RUDDER];
	}
	res->U = U;
	res->beta = beta;
	res->delta = delta;
	res->eta = r->eta;
	res->prop_rate = r->propeller_rate; /* NAN when not given */
	res->motion.speed_const = U;
	res->motion.yaw_const = beta;
	/* a steady turn (rotating arm): the table's yaw rate, as a log's mean */
	const pmm_mode_desc *md = pmm_mode_find(r->mode);
	const int turn = md && md->varied == PMM_VARIED_YAW_RATE;
	if (turn)
		res->motion.yaw_rate_const = p ? r->yaw_rate * (1 + gain[PMM_CH_YAW_RATE]) + off[PMM_CH_YAW_RATE]
					       : r->yaw_rate;
	res->nsamples = res->nused = t->samples > 0 ? (size_t)t->samples : 0;
	res->t0 = res->t1 = 0;
	if (!(U > 0))
		return pmm_error_set(err, PMM_EDATA, r->source, t->line, t->column,
				     "run '%s': the mean carriage speed is %.4g m/s; the prime system needs U > 0",
				     r->id, U);
	const pmm_ship *sh = &c->ship;
	const double q = 0.5 * sh->rho * U * U;
	const double fscale = 1.0 / (q * sh->lpp * sh->lpp), mscale = fscale / sh->lpp;
	/* the model's inertia in a steady turn, added back as to a log */
	double rigid[3] = {0, 0, 0};
	if (turn)
		pmm_steady_turn_inertia(c, &res->motion, rigid);
	res->r_amp = res->motion.yaw_rate_const * sh->lpp / U;
	pmm_component *comp[3] = {&res->X, &res->Y, &res->N};
	for (int k = 0; k < 3; k++) {
		const int primed = (t->primed >> k) & 1, ch = force_channel[k];
		const double sd = (t->sd_given >> k) & 1 ? t->sd[k] : 0;
		const double scale = k == 2 ? mscale : fscale;
		double f = t->force[k], s = sd;
		if (p) {  /* a gain scales a primed value alike; an offset is in SI */
			f = f * (1 + gain[ch]) + (primed ? off[ch] * scale : off[ch]);
			s *= fabs(1 + gain[ch]);
		}
		f += primed ? rigid[k] * scale : rigid[k];
		table_component(comp[k], f, s, t->samples, primed ? 1.0 : scale);
		if (!isfinite(comp[k]->mean) || !isfinite(comp[k]->sd))
			return pmm_error_set(err, PMM_EDATA, r->source, t->line, t->column,
					     "run '%s': %c' is not finite in the prime system (mean carriage speed "
					     "%.4g m/s)", r->id, "XYN"[k], U);
	}
	res->Fn = U / sqrt(G_ACCEL * sh->lpp);
	res->lpp = sh->lpp;
	pmm_run_inertia_flags(c, turn, res); /* as the log of a steady run (lib/analysis.c) */
	if (!t->sd_given)
		snprintf(res->note, sizeof res->note,
			 "means from a steady-force table without standard deviations: taken as exact (se 0, "
			 "as a constant log gives); the fit's residuals give their precision");
	else if (!(t->samples > 0))
		snprintf(res->note, sizeof res->note,
			 "means from a steady-force table without a sample count: the standard error of the "
			 "mean is not known and taken as 0; the fit's residuals give their precision");
	/* its test condition (pmm/condition.h), as a log's; a perturbed
	 * analysis is not judged against the nominal speed */
	return pmm_run_condition_apply(c, r, res, p == NULL, err);
}
