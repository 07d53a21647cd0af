/* Tests of the sensitivity sweeps (pmm/sensitivity.h) on the Esso Osaka
 * reference model (exchanged reading), against runs made here directly:
 * - the baseline point is pmm_sim_run on the model as it is, bit for bit;
 * - a radius-of-gyration point is the model with I'z = m' k^2 set here;
 *   k = 0.25 reproduces the model's own I'z = m'/16;
 * - an x'G point and a rudder-rate point likewise;
 * - eta = n/n0 in a turn at the approach rate is eta = 1 throughout: the
 *   same as a model with eta = 1 substituted into every term (each term
 *   with a factor eta^k folded into the term without it), built here and
 *   sailed with the simulator's own eta;
 * - a larger radius of gyration gives a larger 20/20 overshoot (more
 *   inertia, later check of the yaw);
 * - refusals of out-of-range values. */
#include "check.h"

#include <pmm/sensitivity.h>
#include <stdlib.h>
#include <string.h>

#ifndef PMM_SOURCE_DIR
#define PMM_SOURCE_DIR "."
#endif

static double direct(const pmm_model *m, size_t cond, const pmm_sim_config *cfg,
		     const pmm_sim_manoeuvre *man, const char *what)
{
	pmm_sim_ship *s;
	pmm_error err = {0};
	if (pmm_sim_ship_new(m, cond, &s, &err))
		return NAN;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	pmm_sim_run(s, cfg, man, &r);
	double v = pmm_sim_result_get(&r, what);
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
	return v;
}

/* The model with eta = 1 substituted: every coefficient on a term with
 * eta^k moves to the same term without eta. */
static pmm_model *eta_folded(const pmm_model *m, size_t cond, size_t *out)
{
	pmm_model *f = pmm_model_new();
	const pmm_condition *c = pmm_model_condition(m, cond);
	for (int i = 0; i < PMM_SHIP_COUNT; i++) {
		const pmm_quantity *q = pmm_model_ship(m, i);
		if (q && q->value > 0)
			pmm_model_set_ship(f, i, q->value, q->source, NULL, 0);
	}
	pmm_model_add_condition(f, c->h_T, c->Fn, PMM_REGIME_AHEAD, out);
	pmm_model_set_speed(f, *out, c->speed.value, c->speed.source, NULL, 0);
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		pmm_model_set_mass(f, *out, i, c->mass[i].value, c->mass[i].source, NULL, 0);
	for (int eq = 0; eq < PMM_EQ_COUNT; eq++)
		for (size_t j = 0; j < c->ncoef[eq]; j++) {
			pmm_coef cf = c->coef[eq][j];
			cf.note = NULL;
			cf.term.e[PMM_F_N] = 0;
			const pmm_coef *have = pmm_model_find_coef(f, *out, eq, &cf.term);
			if (have)
				cf.value += have->value;
			pmm_model_set_coef(f, *out, eq, &cf);
		}
	return f;
}

int main(void)
{
	pmm_model *m;
	pmm_error err = {0};
	const char *path = PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv";
	if (pmm_model_read(path, &m, &err)) {
		fprintf(stderr, "%s: %s\n", path, err.text);
		return 1;
	}
	size_t cond = 0; /* deep water */
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	pmm_sim_manoeuvre man[2];
	pmm_sim_manoeuvre_default(&man[0], PMM_SIM_TURN);
	pmm_sim_manoeuvre_default(&man[1], PMM_SIM_ZIGZAG);
	const double k[] = {0.22, 0.25, 0.3}, xg[] = {0.015}, rate[] = {4.0}, eta[] = {PMM_ETA_RATE};
	pmm_sensitivity_sweep sw[] = {{PMM_SENS_GYRATION, 3, k}, {PMM_SENS_XG, 1, xg},
				      {PMM_SENS_RUDDER_RATE, 1, rate}, {PMM_SENS_ETA, 1, eta}};
	pmm_sensitivity_point *p = NULL;
	size_t n = 0;
	CHECK(pmm_sensitivity_run(m, cond, &cfg, man, 2, sw, 4, &p, &n, &err) == PMM_OK, "%s", err.text);
	CHECK(n == 7, "points: %zu", n);
	if (n != 7)
		return 1;
	const pmm_condition *c = pmm_model_condition(m, cond);
	double mm = c->mass[PMM_MASS_M].value, iz = c->mass[PMM_MASS_IZ].value;
	/* baseline */
	double td0 = direct(m, cond, &cfg, &man[0], "tactical diameter");
	double os0 = direct(m, cond, &cfg, &man[1], "overshoot 1");
	CHECK(pmm_sensitivity_get(&p[0], 0, "tactical diameter") == td0, "baseline turn");
	CHECK(pmm_sensitivity_get(&p[0], 1, "overshoot 1") == os0, "baseline zig-zag");
	/* k = 0.25 is the model's m'/16 */
	CHECK_REL(pmm_sensitivity_get(&p[2], 1, "overshoot 1"), os0, 1e-9);
	/* k = 0.3 set here */
	pmm_model *w;
	pmm_model_read(path, &w, &err);
	pmm_model_set_mass(w, cond, PMM_MASS_IZ, mm * 0.09, PMM_SOURCE_ASSUMED, NULL, 0);
	double os3 = direct(w, cond, &cfg, &man[1], "overshoot 1");
	CHECK(fabs(pmm_sensitivity_get(&p[3], 1, "overshoot 1") - os3) < 1e-10 * os3, "k = 0.3: %.17g vs %.17g",
	      pmm_sensitivity_get(&p[3], 1, "overshoot 1"), os3);
	CHECK(os3 > os0 && os0 > pmm_sensitivity_get(&p[1], 1, "overshoot 1"),
	      "overshoot grows with the radius of gyration");
	/* x'G = 0.015, I'z held */
	pmm_model_set_mass(w, cond, PMM_MASS_IZ, iz, PMM_SOURCE_ASSUMED, NULL, 0);
	pmm_model_set_mass(w, cond, PMM_MASS_XG, 0.015, PMM_SOURCE_ASSUMED, NULL, 0);
	CHECK(pmm_sensitivity_get(&p[4], 0, "tactical diameter") == direct(w, cond, &cfg, &man[0], "tactical diameter"),
	      "x'G point");
	pmm_model_free(w);
	/* rudder rate 4 deg/s */
	pmm_sim_config c4 = cfg;
	c4.rudder_rate = 4.0;
	CHECK(pmm_sensitivity_get(&p[5], 1, "overshoot 1") == direct(m, cond, &c4, &man[1], "overshoot 1"),
	      "rudder-rate point");
	/* eta = n/n0 against the model with eta = 1 folded in */
	size_t fc;
	pmm_model *f = eta_folded(m, cond, &fc);
	double tdf = direct(f, fc, &cfg, &man[0], "tactical diameter");
	double tde = pmm_sensitivity_get(&p[6], 0, "tactical diameter");
	printf("eta = n/n0: tactical diameter %.6f m (wrapper) vs %.6f m (eta folded into the model); "
	       "default eta %.6f m\n", tde, tdf, td0);
	CHECK_REL(tde, tdf, 1e-6);
	CHECK(fabs(tde - td0) > 1.0, "the definition of eta matters in a hard turn");
	pmm_model_free(f);
	free(p);
	/* refusals */
	const double bad[] = {0.0};
	pmm_sensitivity_sweep b = {PMM_SENS_GYRATION, 1, bad};
	CHECK(pmm_sensitivity_run(m, cond, &cfg, man, 2, &b, 1, &p, &n, &err) == PMM_ERANGE && !p, "k = 0");
	b.param = PMM_SENS_ETA;
	const double e7[] = {7};
	b.values = e7;
	CHECK(pmm_sensitivity_run(m, cond, &cfg, man, 2, &b, 1, &p, &n, &err) == PMM_ERANGE, "eta 7");
	pmm_sim_manoeuvre st;
	pmm_sim_manoeuvre_default(&st, PMM_SIM_STOP);
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	pmm_sim_ship *s;
	pmm_sim_ship_new(m, cond, &s, &err);
	CHECK(pmm_sensitivity_run_eta(s, &cfg, &st, PMM_ETA_RATE, &r) == PMM_EINVAL, "stop with another eta");
	CHECK(pmm_sensitivity_eta_parse("rate-total") == PMM_ETA_RATE_TOTAL && pmm_sensitivity_eta_parse("x") < 0,
	      "names");
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
	pmm_model_free(m);
	printf("%d passed, %d failed\n", check_passed_, check_failed_);
	return check_failed_ ? 1 : 0;
}
