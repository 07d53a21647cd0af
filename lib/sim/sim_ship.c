/* The ship to simulate: one ahead condition of a model compiled for fast
 * evaluation, its astern overlay (the second X block) when the model has
 * one at the same depth, the ship data the Froude scaling needs, and two
 * facts found from the coefficients: which rudder sign turns the ship to
 * starboard, and the linear derivatives with the stability criterion C. */
#include "sim_private.h"

#include <math.h>
#include <stdlib.h>

void pmm_sim_ship_free(pmm_sim_ship *s)
{
	if (!s)
		return;
	pmm_model_compiled_free(s->ahead);
	pmm_model_compiled_free(s->astern);
	free(s);
}

void pmm_sim_ship_get_info(const pmm_sim_ship *s, pmm_sim_ship_info *info)
{
	*info = s->info;
}

/* A right-hand-side context at model scale, straight at U0, eta = 1. */
static sim_eom probe_eom(const pmm_sim_ship *s)
{
	sim_eom e = { 0 };
	e.ahead = s->ahead;
	e.astern = s->astern;
	e.L = s->info.lpp;
	e.U0 = s->info.U0;
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		e.mass[i] = s->info.mass[i];
	e.u_floor = 1e-6 * e.U0;
	e.u_eta = 1e-3 * e.U0;
	return e;
}

/* Forces (no rigid-body terms) at prime state st. */
static void forces(const pmm_sim_ship *s, const pmm_state *st, double f[3])
{
	pmm_model_eval(s->ahead, st, f);
}

static double dforce(const pmm_sim_ship *s, int eq, int var, double h)
{
	pmm_state p = { 0 }, q = { 0 };
	p.n = q.n = 1.0;
	double *pv = var == 0 ? &p.v : var == 1 ? &p.r : &p.d;
	double *qv = var == 0 ? &q.v : var == 1 ? &q.r : &q.d;
	*pv = h;
	*qv = -h;
	double fp[3], fq[3];
	forces(s, &p, fp);
	forces(s, &q, fq);
	return (fp[eq] - fq[eq]) / (2.0 * h);
}

int pmm_sim_linearise(const pmm_sim_ship *s, pmm_sim_linear *lin)
{
	if (!s || !lin)
		return PMM_EINVAL;
	const double h = 1e-6;
	lin->Yv = dforce(s, PMM_EQ_Y, 0, h);
	lin->Yr = dforce(s, PMM_EQ_Y, 1, h);
	lin->Yd = dforce(s, PMM_EQ_Y, 2, h);
	lin->Nv = dforce(s, PMM_EQ_N, 0, h);
	lin->Nr = dforce(s, PMM_EQ_N, 1, h);
	lin->Nd = dforce(s, PMM_EQ_N, 2, h);
	lin->m = s->info.mass[PMM_MASS_M];
	lin->C = lin->Yv * lin->Nr - lin->Nv * (lin->Yr - lin->m);
	/* [Yv, Yr - m; Nv, Nr] [v; r] = -delta [Yd; Nd] */
	lin->r_per_delta = -(lin->Yv * lin->Nd - lin->Nv * lin->Yd) / lin->C;
	return PMM_OK;
}

/* +1 if a positive delta gives a starboard (positive) yaw acceleration
 * from straight running, -1 if negative; SNAME's -1 when the model has no
 * rudder effect. */
static int find_helm(const pmm_sim_ship *s)
{
	sim_eom e = probe_eom(s);
	pmm_state p = { 0 }, q = { 0 };
	p.n = q.n = 1.0;
	p.d = 0.05;
	q.d = -0.05;
	double ap[3], aq[3];
	if (sim_eom_solve(&e, &p, 1.0, ap) || sim_eom_solve(&e, &q, 1.0, aq))
		return -1;
	return ap[2] - aq[2] > 0.0 ? 1 : -1;
}

static int fill_info(const pmm_model *m, const pmm_condition *c,
		     pmm_sim_ship_info *in, pmm_error *err)
{
	const pmm_quantity *lpp = pmm_model_ship(m, PMM_SHIP_LPP);
	const pmm_quantity *sc = pmm_model_ship(m, PMM_SHIP_SCALE);
	if (!lpp || !(lpp->value > 0.0))
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "the model gives no Lpp (a ship row): the simulation needs the length");
	if (!(c->speed.value > 0.0))
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "condition h/T %g Fn %g has no approach speed U0", c->h_T, c->Fn);
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		if (!isfinite(c->mass[i].value))
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "condition h/T %g Fn %g lacks mass property %d", c->h_T, c->Fn, i);
	in->h_T = c->h_T;
	in->Fn = c->Fn;
	in->lpp = lpp->value;
	in->scale_given = sc && sc->value > 0.0;
	in->scale = in->scale_given ? sc->value : 1.0;
	in->U0 = c->speed.value;
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		in->mass[i] = c->mass[i].value;
	in->has_range = pmm_model_has_range(c);
	for (int i = 0; i < PMM_RANGE_COUNT; i++)
		in->range[i] = c->range[i];
	in->astern_eta = (pmm_range){ NAN, NAN, 0 };
	return PMM_OK;
}

/* The mass matrix at straight running must be invertible with positive
 * diagonal (m' - X'u. > 0 ...), and accelerations must enter linearly. */
static int check_mass_matrix(const pmm_sim_ship *s, pmm_error *err)
{
	pmm_state st = { 0 };
	st.n = 1.0;
	double f[3], a[3][3];
	if (pmm_model_eval_split(s->ahead, &st, f, a) != PMM_OK)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "a term is not linear in the accelerations: no equations of motion");
	const double *M = s->info.mass;
	double d[3] = { M[PMM_MASS_M] - a[0][0], M[PMM_MASS_M] - a[1][1],
			M[PMM_MASS_IZ] - a[2][2] };
	for (int i = 0; i < 3; i++)
		if (!(d[i] > 0.0))
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "mass matrix diagonal %d is %g (rigid body plus added mass must be > 0)",
					     i, d[i]);
	return PMM_OK;
}

static int compile_astern(const pmm_model *m, size_t cond, pmm_sim_ship *s)
{
	const pmm_condition *c = pmm_model_condition(m, cond);
	for (size_t i = 0; i < pmm_model_condition_count(m); i++) {
		const pmm_condition *o = pmm_model_condition(m, i);
		if (o->regime == PMM_REGIME_ASTERN && o->h_T == c->h_T) {
			int st = pmm_model_compile(m, cond, i, &s->astern);
			s->info.has_astern = st == PMM_OK;
			s->info.astern_eta = o->range[PMM_RANGE_ETA];
			return st;
		}
	}
	return PMM_OK;
}

int pmm_sim_ship_new(const pmm_model *m, size_t cond, pmm_sim_ship **out,
		     pmm_error *err)
{
	pmm_error_clear(err);
	if (!out)
		return PMM_EINVAL;
	*out = NULL;
	const pmm_condition *c = m ? pmm_model_condition(m, cond) : NULL;
	if (!c)
		return PMM_EINVAL;
	if (c->regime != PMM_REGIME_AHEAD)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "condition h/T %g Fn %g is an astern overlay, not a full model", c->h_T, c->Fn);
	pmm_sim_ship *s = calloc(1, sizeof *s);
	if (!s)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	int st = fill_info(m, c, &s->info, err);
	if (!st)
		st = pmm_model_compile(m, cond, PMM_MODEL_NO_OVERLAY, &s->ahead);
	if (!st)
		st = compile_astern(m, cond, s);
	if (!st)
		st = check_mass_matrix(s, err);
	if (st) {
		pmm_sim_ship_free(s);
		if (err && !err->text[0])  /* the compiler has no error record */
			pmm_error_set(err, st, NULL, 0, 0, "cannot compile condition h/T %g Fn %g (%s)", c->h_T,
				      c->Fn, pmm_error_string(st));
		return st;
	}
	s->info.helm = find_helm(s);
	*out = s;
	return PMM_OK;
}
