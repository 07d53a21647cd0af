/* Defaults of a run and of each manoeuvre, the manoeuvre names and the
 * result container (named measures, history, events, spiral points). The
 * entry point pmm_sim_run is lib/sim_manoeuvre.c's. */
#include "names.h"
#include "sim_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void pmm_sim_config_default(pmm_sim_config *c)
{
	memset(c, 0, sizeof *c);
	c->full_scale = 1;
	c->stepper = PMM_SIM_RK8PD;
	c->rtol = PMM_SIM_DEFAULT_RTOL;
	c->rudder_rate = PMM_SIM_DEFAULT_RUDDER_RATE;
	c->rudder_max = PMM_SIM_DEFAULT_RUDDER_MAX;
	c->engine_time = 0.0;
	c->r_max = PMM_SIM_DEFAULT_R_MAX;
	c->speed_max = PMM_SIM_DEFAULT_SPEED_MAX;
	c->stop_speed = PMM_SIM_DEFAULT_STOP_SPEED;
	c->t_max = PMM_SIM_DEFAULT_T_MAX;
	c->record_dt = 0.0;
	c->paper_rigid_body = 0;
}

void pmm_sim_manoeuvre_default(pmm_sim_manoeuvre *m, int kind)
{
	memset(m, 0, sizeof *m);
	m->kind = kind;
	m->side = 1;
	m->rudder = kind == PMM_SIM_ZIGZAG ? 20.0 : kind == PMM_SIM_STOP ? 0.0 : 35.0;
	m->psi = 20.0;
	m->speed = kind == PMM_SIM_ACCEL ? 0.3 : 1.0;
	m->rate = NAN;
	m->heading_end = 360.0;
	m->overshoots = 3;
	m->spiral_max = kind == PMM_SIM_REVERSE_SPIRAL ? 0.6 : 25.0;
	m->spiral_step = kind == PMM_SIM_REVERSE_SPIRAL ? 0.01 : 1.0;
	m->hold = kind == PMM_SIM_PULLOUT ? 120.0 : kind == PMM_SIM_SPIRAL ? 200.0 : 20.0;
	if (kind == PMM_SIM_STRAIGHT)
		m->rudder = 0.0;
}

static const char *const kind_names[PMM_SIM_KIND_COUNT] = {
	"straight", "turn", "zigzag", "spiral", "reverse-spiral",
	"stop", "coast", "accel", "pullout",
};

PMM_NAME_PAIR(pmm_sim_kind_parse, pmm_sim_kind_name, kind_names, PMM_SIM_KIND_COUNT)

static const char *const stepper_names[PMM_SIM_STEPPER_COUNT] = {
	[PMM_SIM_RK8PD] = "rk8pd", [PMM_SIM_RKF45] = "rkf45", [PMM_SIM_RKCK] = "rkck"};

PMM_NAME_PAIR(pmm_sim_stepper_parse, pmm_sim_stepper_name, stepper_names, PMM_SIM_STEPPER_COUNT)

void pmm_sim_result_init(pmm_sim_result *r)
{
	memset(r, 0, sizeof *r);
}

void pmm_sim_result_free(pmm_sim_result *r)
{
	if (!r)
		return;
	free(r->sample);
	free(r->event);
	free(r->spiral);
	pmm_sim_result_init(r);
}

double pmm_sim_result_get(const pmm_sim_result *r, const char *name)
{
	for (size_t i = 0; i < r->nmeasure; i++)
		if (!strcmp(r->measure[i].name, name))
			return r->measure[i].value;
	return NAN;
}

void sim_measure_at(pmm_sim_result *r, const char *name, double value,
		    const char *unit, double t)
{
	if (r->nmeasure == PMM_SIM_MAX_MEASURES)
		return;
	pmm_sim_measure *m = &r->measure[r->nmeasure++];
	m->name = name;
	m->value = value;
	m->unit = unit;
	m->length = !strcmp(unit, "m");
	m->outside = 0;
	for (size_t i = 0; i < r->nrange_warn; i++)
		if (!(r->range_warn[i].t > t))
			m->outside = 1;
}

void sim_measure(pmm_sim_result *r, const char *name, double value,
		 const char *unit)
{
	sim_measure_at(r, name, value, unit, INFINITY);
}
