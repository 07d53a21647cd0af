/* The tested range (issue 16): the model file's `range` rows (read, written
 * back bit for bit, refused when half given or reversed); the simulator's
 * warnings on the Esso Osaka deep-water 35 deg turn with either reading of
 * the ahead X block's eta rows (eta = (n/n0)(U0/u) leaves the campaign's
 * 0.5-1.5), the crossing checked against an independent bracket from the
 * run's own step-by-step history; measures taken before the crossing
 * unmarked, after it marked; a 10/10 zig-zag that stays inside and warns of
 * nothing; a model without a range: nothing checked, nothing claimed. */
#include "check.h"
#include "simcase.h"
#include "tmpdir.h"

#include <pmm/sim.h>

#include <math.h>
#include <string.h>

#define ESSO PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv"
#define DEG (M_PI / 180.0)

/* The campaign's tested range (testdata/esso-osaka/plan.ini): eta 0.5-1.5,
 * drift +-20 deg, rudder +-35 deg, r' up to 0.6. */
static void set_campaign_range(pmm_model *m, size_t c)
{
	pmm_model_set_range(m, c, PMM_RANGE_ETA, 0.5, 1.5, 0);
	pmm_model_set_range(m, c, PMM_RANGE_V, -sin(20 * DEG), sin(20 * DEG), 0);
	pmm_model_set_range(m, c, PMM_RANGE_R, -0.6, 0.6, 0);
	pmm_model_set_range(m, c, PMM_RANGE_DELTA, -35 * DEG, 35 * DEG, 0);
	pmm_model_set_range(m, c, PMM_RANGE_BETA, -20 * DEG, 20 * DEG, 0);
}

static pmm_model *deep_model(int earlier_reading, size_t *deep)
{
	pmm_model *m = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	if (!m)
		return NULL;
	CHECK(pmm_model_find(m, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-9, deep) == PMM_OK, "deep");
	if (earlier_reading) { /* the two eta rows the other way round */
		pmm_model_set(m, *deep, PMM_EQ_X, "n", 128.9e-5, PMM_SOURCE_GIVEN);
		pmm_model_set(m, *deep, PMM_EQ_X, "nn", -22.2e-5, PMM_SOURCE_GIVEN);
	}
	return m;
}

static void test_file(void)
{
	char dir[512], path[600];
	if (test_tmpdir_make(dir, sizeof dir, "sim-range"))
		return;
	size_t deep;
	pmm_model *m = deep_model(0, &deep);
	if (!m)
		return;
	set_campaign_range(m, deep);
	pmm_model_set_range(m, deep, PMM_RANGE_U, -0.1, 0.1, 0);
	snprintf(path, sizeof path, "%s/m.csv", dir);
	pmm_error err = {0};
	CHECK(pmm_model_write(m, path, &err) == PMM_OK, "write: %s", err.text);
	pmm_model *b = NULL;
	CHECK(pmm_model_read(path, &b, &err) == PMM_OK, "read back: %s", err.text);
	if (b) {
		const pmm_condition *x = pmm_model_condition(m, deep), *y = pmm_model_condition(b, deep);
		for (int q = 0; q < PMM_RANGE_COUNT; q++)
			CHECK(x->range[q].lo == y->range[q].lo && x->range[q].hi == y->range[q].hi, "range %s",
			      pmm_model_range_name(q));
		CHECK(pmm_model_has_range(y), "has a range");
		CHECK(!pmm_model_has_range(pmm_model_condition(b, 1)), "the other conditions have none");
	}
	pmm_model_free(b);
	pmm_model_free(m);
	/* refused: one bound only, min > max, an unknown quantity */
	static const char *const bad[3][2] = {
		{ "range,1.5,0.0655,ahead,eta_min,0.5,,,measured,\n", "eta_min without eta_max" },
		{ "range,1.5,0.0655,ahead,v_min,0.2,,,,\nrange,1.5,0.0655,ahead,v_max,0.1,,,,\n", "expected v_min <= v_max" },
		{ "range,1.5,0.0655,ahead,speed_min,0.2,,,,\n", "expected eta, v, r, delta, beta or u" },
	};
	for (int i = 0; i < 3; i++) {
		FILE *f = fopen(path, "w");
		if (!f)
			break;
		fprintf(f, "record,h/T,Fn,regime,name,value,std_error,t_ratio,source,note\n"
			   "ship,,,,Lpp,8,,,measured,\ncondition,1.5,0.0655,ahead,U0,0.5,,,measured,\n"
			   "mass,1.5,0.0655,ahead,m,0.018,,,measured,\nmass,1.5,0.0655,ahead,Iz,0.001,,,assumed,\n"
			   "mass,1.5,0.0655,ahead,xG,0,,,assumed,\n%s", bad[i][0]);
		fclose(f);
		pmm_model *z = NULL;
		int st = pmm_model_read(path, &z, &err);
		CHECK(st != PMM_OK && !z && strstr(err.text, bad[i][1]) && err.line >= 7, "bad range %d: %s (line %ld)",
		      i, err.text, err.line);
	}
	test_tmpdir_remove(dir);
}

/* The deep-water 35 deg turn leaves the eta range once; where, checked
 * against the run's own history of every step. */
static void test_deep_turn(int earlier, double heading_lo, double heading_hi)
{
	size_t deep;
	pmm_model *m = deep_model(earlier, &deep);
	if (!m)
		return;
	set_campaign_range(m, deep);
	pmm_sim_ship *s = test_sim_ship(m, deep);
	pmm_model_free(m);
	if (!s)
		return;
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	c.record_dt = -1.0; /* every accepted step */
	pmm_sim_manoeuvre man;
	pmm_sim_manoeuvre_default(&man, PMM_SIM_TURN);
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	int st = pmm_sim_run(s, &c, &man, &r);
	CHECK(st == PMM_OK || earlier, "turn: %s", r.message);
	CHECK(r.range_checked == 1, "checked");
	const pmm_sim_range_warning *w = NULL;
	size_t neta = 0;
	for (size_t i = 0; i < r.nrange_warn; i++)
		if (r.range_warn[i].quantity == PMM_RANGE_ETA) {
			w = &r.range_warn[i];
			neta++;
		}
	CHECK(neta == 1, "one eta warning (%zu)", neta);
	if (w) {
		printf("%s reading: eta leaves [0.5, 1.5] at t = %.2f s, heading %.1f deg, at most %.3f\n",
		       earlier ? "earlier" : "revised", w->t, w->heading, w->extreme);
		CHECK(w->heading > heading_lo && w->heading < heading_hi, "heading %.2f", w->heading);
		CHECK(w->value == 1.5 && w->extreme > 1.5, "value %g, extreme %g", w->value, w->extreme);
		/* bracket from the history: the last sample inside before t, the first outside after */
		double t_in = -1, t_out = INFINITY;
		for (size_t i = 0; i < r.nsample; i++) {
			const pmm_sim_sample *p = &r.sample[i];
			if (p->eta <= 1.5 && p->t <= w->t)
				t_in = fmax(t_in, p->t);
			if (p->eta > 1.5 && p->t < t_out)
				t_out = p->t;
		}
		CHECK(t_in >= 0 && t_in <= w->t && w->t <= t_out, "bracket %g <= %g <= %g", t_in, w->t, t_out);
		double adv_outside = -1, td_outside = -1;
		for (size_t i = 0; i < r.nmeasure; i++) {
			if (!strcmp(r.measure[i].name, "advance"))
				adv_outside = r.measure[i].outside;
			if (!strcmp(r.measure[i].name, "tactical diameter"))
				td_outside = r.measure[i].outside;
		}
		if (w->heading > 90)
			CHECK(adv_outside == 0, "advance (at 90 deg) was taken inside");
		if (w->heading < 180 && !isnan(pmm_sim_result_get(&r, "tactical diameter")))
			CHECK(td_outside == 1, "tactical diameter (at 180 deg) is marked");
		char buf[320];
		pmm_sim_range_describe(w, buf, sizeof buf);
		CHECK(strstr(buf, "eta left the tested range [0.5, 1.5] at t = ") != NULL, "%s", buf);
	}
	pmm_sim_result_free(&r);
	/* a 10/10 zig-zag stays inside: no warning, nothing marked */
	pmm_sim_manoeuvre_default(&man, PMM_SIM_ZIGZAG);
	man.rudder = 10;
	man.psi = 10;
	c.record_dt = 0;
	pmm_sim_result_init(&r);
	st = pmm_sim_run(s, &c, &man, &r);
	CHECK(st == PMM_OK && r.range_checked && r.nrange_warn == 0, "10/10 inside: %zu warnings", r.nrange_warn);
	for (size_t i = 0; i < r.nmeasure; i++)
		CHECK(!r.measure[i].outside, "%s not marked", r.measure[i].name);
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
}

/* The reference model records no range: the simulator checks nothing. */
static void test_no_range(void)
{
	pmm_model *m = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	if (!m)
		return;
	pmm_sim_ship *s = test_sim_ship(m, 0);
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(s, &in);
	CHECK(!in.has_range, "no range in the reference model");
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_sim_manoeuvre man;
	pmm_sim_manoeuvre_default(&man, PMM_SIM_TURN);
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	CHECK(pmm_sim_run(s, &c, &man, &r) == PMM_OK, "%s", r.message);
	CHECK(!r.range_checked && r.nrange_warn == 0, "not checked");
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
	pmm_model_free(m);
}

int main(void)
{
	test_file();
	test_deep_turn(0, 95.0, 130.0); /* revised reading: about 110 deg */
	test_deep_turn(1, 85.0, 97.0);  /* earlier reading: about 91 deg (the issue) */
	test_no_range();
	return CHECK_DONE();
}
