/* Sweeps of what the PMM tests do not measure: the radius of gyration, x'G,
 * the rudder rate and the definition of eta. Each point is the model with
 * one of them changed (the others as in the model), compiled afresh and
 * sailed through every manoeuvre; the point keeps the measures, or the
 * status and message of a run that diverged. */
#include "names.h"

#include <pmm/model.h>
#include <pmm/sim.h>

#include <pmm/sensitivity.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const eta_text[PMM_ETA_COUNT] = {
	[PMM_ETA_RATE_SPEED] = "(n/n0)(U0/u)", [PMM_ETA_RATE] = "n/n0", [PMM_ETA_RATE_TOTAL] = "(n/n0)(U0/U)"};
static const char *const eta_names[PMM_ETA_COUNT] = {
	[PMM_ETA_RATE_SPEED] = "rate-speed", [PMM_ETA_RATE] = "rate", [PMM_ETA_RATE_TOTAL] = "rate-total"};
static const char *const param_names[PMM_SENS_PARAMS] = {
	[PMM_SENS_GYRATION] = "radius of gyration k/L", [PMM_SENS_XG] = "x'G",
	[PMM_SENS_RUDDER_RATE] = "rudder rate", [PMM_SENS_ETA] = "eta definition"};

const char *pmm_sensitivity_eta_text(int def)
{
	return pmm_name_at(eta_text, PMM_ETA_COUNT, def);
}

const char *pmm_sensitivity_eta_name(int def)
{
	return pmm_name_at(eta_names, PMM_ETA_COUNT, def);
}

int pmm_sensitivity_eta_parse(const char *s)
{
	if (s && !strcmp(s, "default"))
		return PMM_ETA_RATE_SPEED;
	return pmm_name_index(s, eta_names, PMM_ETA_COUNT);
}

const char *pmm_sensitivity_param_name(int param)
{
	return param == PMM_SENS_BASE ? "baseline" : pmm_name_at(param_names, PMM_SENS_PARAMS, param);
}

double pmm_sensitivity_get(const pmm_sensitivity_point *p, size_t k, const char *name)
{
	if (k >= PMM_SENS_MAX_MANOEUVRES || p->status[k])
		return NAN;
	for (size_t i = 0; i < p->nmeasure[k]; i++)
		if (!strcmp(p->measure[k][i].name, name))
			return p->measure[k][i].value;
	return NAN;
}

static int check_value(int param, double v)
{
	switch (param) {
	case PMM_SENS_GYRATION: return v > 0 && v < 1 ? PMM_OK : PMM_ERANGE;
	case PMM_SENS_XG: return fabs(v) < 0.5 ? PMM_OK : PMM_ERANGE;
	case PMM_SENS_RUDDER_RATE: return v > 0 && isfinite(v) ? PMM_OK : PMM_ERANGE;
	case PMM_SENS_ETA: return v == 0 || v == 1 || v == 2 ? PMM_OK : PMM_ERANGE;
	default: return PMM_EINVAL;
	}
}

/* One point: the model copy w with the parameter set, sailed. */
static int sail_point(pmm_model *w, const pmm_sim_config *cfg0, const pmm_sim_manoeuvre *man,
		      size_t nman, int param, double value, pmm_sensitivity_point *p, pmm_error *err)
{
	const pmm_condition *c = pmm_model_condition(w, 0);
	double m = c->mass[PMM_MASS_M].value, iz0 = c->mass[PMM_MASS_IZ].value, xg0 = c->mass[PMM_MASS_XG].value;
	pmm_sim_config cfg = *cfg0;
	int eta = PMM_ETA_RATE_SPEED;
	double iz = iz0, xg = xg0;
	if (param == PMM_SENS_GYRATION)
		iz = m * value * value;
	else if (param == PMM_SENS_XG)
		xg = value;
	else if (param == PMM_SENS_RUDDER_RATE)
		cfg.rudder_rate = value;
	else if (param == PMM_SENS_ETA)
		eta = (int)value;
	pmm_model_set_mass(w, 0, PMM_MASS_IZ, iz, PMM_SOURCE_ASSUMED, NULL, 0);
	pmm_model_set_mass(w, 0, PMM_MASS_XG, xg, PMM_SOURCE_ASSUMED, NULL, 0);
	memset(p, 0, sizeof *p);
	p->param = param;
	p->value = value;
	p->Iz = iz;
	p->xG = xg;
	pmm_sim_ship *s = NULL;
	int st = pmm_sim_ship_new(w, 0, &s, err);
	pmm_model_set_mass(w, 0, PMM_MASS_IZ, iz0, PMM_SOURCE_ASSUMED, NULL, 0);
	pmm_model_set_mass(w, 0, PMM_MASS_XG, xg0, PMM_SOURCE_ASSUMED, NULL, 0);
	if (st)
		return st;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	for (size_t k = 0; !st && k < nman; k++) {
		int rs = pmm_sensitivity_run_eta(s, &cfg, &man[k], eta, &r);
		if (rs == PMM_ERANGE || rs == PMM_EINVAL || rs == PMM_ENOMEM) {
			st = pmm_error_set(err, rs, NULL, 0, 0, "%s: %s", pmm_sim_kind_name(man[k].kind),
					   r.message[0] ? r.message : pmm_error_string(rs));
			break;
		}
		p->status[k] = rs;
		snprintf(p->message[k], sizeof p->message[k], "%.159s", r.message);
		p->nmeasure[k] = r.nmeasure;
		memcpy(p->measure[k], r.measure, r.nmeasure * sizeof r.measure[0]);
		p->L = r.L;
	}
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
	return st;
}

int pmm_sensitivity_run(const pmm_model *m, size_t cond, const pmm_sim_config *cfg,
			const pmm_sim_manoeuvre *man, size_t nman,
			const pmm_sensitivity_sweep *sweeps, size_t nsweep,
			pmm_sensitivity_point **points, size_t *npoints, pmm_error *err)
{
	pmm_error_clear(err);
	if (!m || !cfg || !man || !points || !npoints || (nsweep && !sweeps))
		return PMM_EINVAL;
	*points = NULL;
	*npoints = 0;
	if (nman == 0 || nman > PMM_SENS_MAX_MANOEUVRES)
		return pmm_error_set(err, PMM_ERANGE, NULL, 0, 0, "1 to %d manoeuvres", PMM_SENS_MAX_MANOEUVRES);
	size_t total = 1;
	for (size_t i = 0; i < nsweep; i++) {
		for (size_t j = 0; j < sweeps[i].n; j++)
			if (check_value(sweeps[i].param, sweeps[i].values[j]))
				return pmm_error_set(err, PMM_ERANGE, NULL, 0, 0, "%s: value %g out of range",
						     pmm_sensitivity_param_name(sweeps[i].param), sweeps[i].values[j]);
		total += sweeps[i].n;
	}
	pmm_model *w = NULL;
	int st = pmm_model_copy_condition(m, cond, &w);
	pmm_sensitivity_point *p = st ? NULL : calloc(total, sizeof *p);
	if (!st && !p)
		st = PMM_ENOMEM;
	size_t n = 0;
	if (!st)
		st = sail_point(w, cfg, man, nman, PMM_SENS_BASE, NAN, &p[n++], err);
	for (size_t i = 0; !st && i < nsweep; i++)
		for (size_t j = 0; !st && j < sweeps[i].n; j++)
			st = sail_point(w, cfg, man, nman, sweeps[i].param, sweeps[i].values[j], &p[n++], err);
	pmm_model_free(w);
	if (st) {
		free(p);
		return st;
	}
	*points = p;
	*npoints = n;
	return PMM_OK;
}
