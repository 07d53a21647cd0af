/* Manoeuvre logic and numerics of the simulator: zig-zag executes at the
 * execute headings and overshoots measured from the execute heading (not
 * the approach course); turning-circle crossings at exactly 90 and 180 deg;
 * the rudder servo's rate and no hidden angle cap; refused orders; the
 * convergence of the measures when the tolerance tightens tenfold; the Esso
 * Osaka reference models in both readings of the cross-coupling rows (the
 * labelled one diverges, cleanly); stopping with the astern block; and the
 * trial-values file. */
#include "check.h"

#include <pmm/sim.h>
#include <pmm/trials.h>

#include <math.h>
#include <string.h>

#define SIM_DIR PMM_SOURCE_DIR "/testdata/sim/"
#define ESSO PMM_SOURCE_DIR "/testdata/esso-osaka/"
#define DEG (M_PI / 180.0)

static pmm_sim_ship *ship(const char *file, double h_T)
{
	pmm_error err = {0};
	pmm_model *m = NULL;
	int st = pmm_model_read(file, &m, &err);
	CHECK(st == PMM_OK, "read %s: %s", file, err.text);
	if (st)
		return NULL;
	size_t c = 0;
	st = pmm_model_find(m, h_T, 0, PMM_REGIME_AHEAD, 1.0, &c);
	pmm_sim_ship *s = NULL;
	if (!st)
		st = pmm_sim_ship_new(m, c, &s, &err);
	CHECK(st == PMM_OK, "ship %s h/T %g: %s", file, h_T, err.text);
	pmm_model_free(m); /* the ship keeps what it needs */
	return s;
}

static void test_zigzag_logic(void)
{
	pmm_sim_ship *s = ship(SIM_DIR "cubic-stable.csv", 10);
	if (!s)
		return;
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_ZIGZAG);
	m.rudder = 15.0;
	m.psi = 10.0;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	int st = pmm_sim_run(s, &c, &m, &r);
	CHECK(st == PMM_OK, "zigzag: %s", r.message);
	int nexec = 0, next = 0;
	double last_exec = 0;
	for (size_t i = 0; i < r.nevent; i++) {
		const pmm_sim_event *e = &r.event[i];
		if (e->kind == PMM_SIM_EV_EXECUTE) {
			/* ITTC numbering: execute 1 is the first rudder order at t = 0 */
			double want = nexec == 0 ? 0.0 : (nexec % 2 ? 10.0 : -10.0) * DEG;
			if (nexec == 0)
				CHECK(e->at.t == 0.0, "the first execute is the first rudder order");
			CHECK_NEAR(e->at.psi, want, 1e-9);
			last_exec = e->at.psi;
			nexec++;
		} else if (e->kind == PMM_SIM_EV_EXTREME) {
			CHECK_NEAR(e->at.r, 0.0, 1e-9 * r.U_app / r.L);
			static const char *const names[3] = { "overshoot 1", "overshoot 2", "overshoot 3" };
			double os = (last_exec > 0 ? 1 : -1) * (e->at.psi - last_exec) / DEG;
			if (next < 3)
				CHECK_NEAR(pmm_sim_result_get(&r, names[next]), os, 1e-9);
			next++;
		}
	}
	CHECK(nexec == 4 && next == 3, "%d executes, %d extremes", nexec, next);
	/* ITTC 7.5-04-02-01 / IMO: the second execute is the first reversal at +psi,
	 * the third the second reversal; the period is one cycle (second to fourth) */
	double t2 = NAN, t3 = NAN, t4 = NAN;
	for (size_t i = 0, k = 0; i < r.nevent; i++)
		if (r.event[i].kind == PMM_SIM_EV_EXECUTE) {
			if (k == 1)
				t2 = r.event[i].at.t;
			else if (k == 2)
				t3 = r.event[i].at.t;
			else if (k == 3)
				t4 = r.event[i].at.t;
			k++;
		}
	CHECK_NEAR(pmm_sim_result_get(&r, "time to second execute"), t2, 1e-9);
	CHECK_NEAR(pmm_sim_result_get(&r, "time to third execute"), t3, 1e-9);
	CHECK_NEAR(pmm_sim_result_get(&r, "period"), t4 - t2, 1e-9);
	CHECK(isnan(pmm_sim_result_get(&r, "time to first execute")), "no 'time to first execute' (it is 0)");
	CHECK(r.side == 1, "the result names the first side");
	CHECK(pmm_sim_result_get(&r, "overshoot 1") > 0, "a positive overshoot");
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
}

/* The rudder moves at the servo rate to any angle up to the limit: no
 * hidden cap; an order beyond the limit is refused. */
static void test_rudder_servo(void)
{
	pmm_sim_ship *s = ship(SIM_DIR "cubic-stable.csv", 10);
	if (!s)
		return;
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	c.rudder_max = 45.0;
	c.rudder_rate = 3.0;
	c.record_dt = 0.5;
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_TURN);
	m.rudder = 45.0;
	m.heading_end = 90.0;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	int st = pmm_sim_run(s, &c, &m, &r);
	CHECK(st == PMM_OK, "turn 45: %s", r.message);
	double dmax = 0;
	for (size_t i = 0; i < r.nsample; i++) {
		const pmm_sim_sample *p = &r.sample[i];
		double want = fmin(3.0 * p->t, 45.0) * DEG;
		CHECK_NEAR(fabs(p->delta), want, 1e-12);
		dmax = fmax(dmax, fabs(p->delta));
	}
	CHECK_NEAR(dmax, 45.0 * DEG, 1e-12);
	c.rudder_max = 35.0;
	st = pmm_sim_run(s, &c, &m, &r);
	CHECK(st == PMM_ERANGE, "45 deg beyond a 35 deg limit: %d", st);
	/* crossings are located: the 90 deg heading event is at 90 deg */
	c.rudder_max = 45.0;
	c.record_dt = 0;
	st = pmm_sim_run(s, &c, &m, &r);
	CHECK(r.nevent >= 2 && fabs(r.event[r.nevent - 1].at.psi - M_PI / 2) < 1e-10, "psi at 90 event");
	CHECK_NEAR(pmm_sim_result_get(&r, "advance"), r.event[r.nevent - 1].at.x, 1e-9);
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
}

/* Measures change by less than 1e-6 (relative) when rtol goes from 1e-8
 * to 1e-9: the documented convergence of the Esso Osaka turn and 20/20. */
static void test_convergence(void)
{
	pmm_sim_ship *s = ship(ESSO "models/esso-osaka-exchanged.csv", 11.9);
	if (!s)
		return;
	const int kinds[2] = { PMM_SIM_TURN, PMM_SIM_ZIGZAG };
	for (int k = 0; k < 2; k++) {
		pmm_sim_config c;
		pmm_sim_config_default(&c);
		pmm_sim_manoeuvre m;
		pmm_sim_manoeuvre_default(&m, kinds[k]);
		pmm_sim_result a, b;
		pmm_sim_result_init(&a);
		pmm_sim_result_init(&b);
		int sa = pmm_sim_run(s, &c, &m, &a);
		c.rtol = 1e-9;
		int sb = pmm_sim_run(s, &c, &m, &b);
		CHECK(sa == PMM_OK && sb == PMM_OK, "runs: %s %s", a.message, b.message);
		for (size_t i = 0; i < a.nmeasure && i < b.nmeasure; i++) {
			double x = a.measure[i].value, y = b.measure[i].value;
			CHECK(fabs(x - y) <= 1e-6 * fmax(fabs(y), 1e-3), "%s: %.12g vs %.12g",
			      a.measure[i].name, x, y);
		}
		pmm_sim_result_free(&a);
		pmm_sim_result_free(&b);
	}
	pmm_sim_ship_free(s);
}

/* The reference models: exchanged reading sails (values in
 * docs/simulation.md), labelled reading runs away in the 35 deg turn within
 * about three minutes, with a message and without NaN rows. */
static void test_esso_readings(void)
{
	const double depth[3] = { 11.9, 1.5, 1.2 };
	/* documented, 20/20 at U0 (revised eta rows: starboard was 9.24, 8.61,
	 * 4.66 with the earlier reading); port entry, the paper's, is larger
	 * through the propeller-asymmetry terms Y'0, Y'eta, N'0, N'eta */
	const double os1[3] = { 9.23, 8.60, 4.66 };
	const double os1_port[3] = { 10.04, 9.96, 5.36 };
	for (int i = 0; i < 3; i++) {
		pmm_sim_ship *s = ship(ESSO "models/esso-osaka-exchanged.csv", depth[i]);
		pmm_sim_ship *l = ship(ESSO "models/esso-osaka-labelled.csv", depth[i]);
		if (!s || !l)
			return;
		pmm_sim_config c;
		pmm_sim_config_default(&c);
		c.record_dt = 10.0;
		pmm_sim_manoeuvre m;
		pmm_sim_manoeuvre_default(&m, PMM_SIM_ZIGZAG);
		pmm_sim_result r;
		pmm_sim_result_init(&r);
		int st = pmm_sim_run(s, &c, &m, &r);
		CHECK(st == PMM_OK, "h/T %g zigzag: %s", depth[i], r.message);
		CHECK_NEAR(pmm_sim_result_get(&r, "overshoot 1"), os1[i], 0.01);
		m.side = -1;
		st = pmm_sim_run(s, &c, &m, &r);
		CHECK(st == PMM_OK && r.side == -1, "h/T %g port zigzag: %s", depth[i], r.message);
		CHECK_NEAR(pmm_sim_result_get(&r, "overshoot 1"), os1_port[i], 0.01);
		pmm_sim_manoeuvre_default(&m, PMM_SIM_TURN);
		st = pmm_sim_run(s, &c, &m, &r);
		CHECK(st == PMM_OK, "h/T %g turn: %s", depth[i], r.message);
		st = pmm_sim_run(l, &c, &m, &r);
		CHECK(st == PMM_EDIVERGE, "labelled h/T %g turn diverges: %d", depth[i], st);
		CHECK(strstr(r.message, "yaw rate ran away") != NULL, "message %s", r.message);
		CHECK(r.nsample > 0 && r.sample[r.nsample - 1].t < 200.0, "runaway within 200 s");
		for (size_t k = 0; k < r.nsample; k++)
			CHECK(isfinite(r.sample[k].r) && isfinite(r.sample[k].x), "finite rows");
		pmm_sim_result_free(&r);
		pmm_sim_ship_free(s);
		pmm_sim_ship_free(l);
	}
}

static void test_stopping(void)
{
	pmm_sim_ship *e = ship(ESSO "models/esso-osaka-exchanged.csv", 11.9);
	pmm_sim_ship *s = ship(SIM_DIR "linear-stable.csv", 10);
	if (!e || !s)
		return;
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_STOP);
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	int st = pmm_sim_run(e, &c, &m, &r);
	CHECK(st == PMM_OK && r.astern_overlay == 1, "esso stop: %s", r.message);
	double track = pmm_sim_result_get(&r, "track reach"), head = pmm_sim_result_get(&r, "head reach");
	CHECK(track >= head && head > 0, "track %g head %g", track, head);
	st = pmm_sim_run(s, &c, &m, &r);
	CHECK(st == PMM_OK && r.astern_overlay == 0, "synthetic stop: %s", r.message);
	/* symmetric ship, no rudder: straight stop */
	CHECK_NEAR(pmm_sim_result_get(&r, "lateral deviation"), 0.0, 1e-9);
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(e);
	pmm_sim_ship_free(s);
}

static void test_trials_file(void)
{
	pmm_trials *t = NULL;
	pmm_error err = {0};
	int st = pmm_trials_read(ESSO "trials.csv", &t, &err);
	CHECK(st == PMM_OK, "trials: %s", err.text);
	if (st)
		return;
	CHECK(t->n == 9, "%zu rows", t->n);
	CHECK(t->row[0].kind == PMM_SIM_ZIGZAG && t->row[0].trial == 9.5 && t->row[0].paper == 9.7,
	      "first row");
	CHECK(t->row[1].h_T == 1.5 && t->row[2].trial == 7.8 && t->row[2].speed_kn == 7.3, "rows 2-3");
	CHECK(t->row[3].kind == PMM_SIM_TURN && t->row[3].side == -1 && isnan(t->row[3].trial), "turn row");
	pmm_sim_ship_info in = { 0 };
	in.U0 = 0.5848;
	in.scale = 40;
	pmm_sim_manoeuvre m;
	pmm_trials_manoeuvre(&t->row[0], &in, &m);
	CHECK_REL(m.speed, 7.3 * PMM_SIM_KNOT / (0.5848 * sqrt(40.0)), 1e-12);
	/* the paper's zig-zags are port entry */
	CHECK(m.rudder == 20 && m.psi == 20 && m.side == -1 && t->row[0].side == -1, "zig-zag orders");
	pmm_trials_free(t);
	/* a bad file: line and field */
	const char *bad = "/tmp/pmm_test_sim_trials_bad.csv";
	FILE *f = fopen(bad, "w");
	if (f) {
		fputs("manoeuvre,h/T,speed_kn,side,rudder_deg,psi_deg,measure,trial,paper,unit,source,note\n"
		      "zigzag,1.5,7.3,starboard,20,20,overshoot 1,9.5,,deg,x,y\n"
		      "zigzag,1.5,fast,starboard,20,20,overshoot 1,9.5,,deg,x,y\n", f);
		fclose(f);
		st = pmm_trials_read(bad, &t, &err);
		CHECK(st == PMM_EPARSE && err.line == 3 && err.column == 3, "bad number: %d line %ld col %ld",
		      st, err.line, err.column);
		remove(bad);
	}
	/* a side left empty: not stated (0), and the manoeuvre keeps the default */
	f = fopen(bad, "w");
	if (f) {
		fputs("manoeuvre,h/T,speed_kn,side,rudder_deg,psi_deg,measure,trial,paper,unit,source,note\n"
		      "zigzag,1.5,7.3,,20,20,overshoot 1,9.5,,deg,x,y\n", f);
		fclose(f);
		st = pmm_trials_read(bad, &t, &err);
		CHECK(st == PMM_OK && t->row[0].side == 0, "side not stated: %s", err.text);
		if (st == PMM_OK) {
			CHECK(pmm_trials_manoeuvre(&t->row[0], &in, &m) == PMM_OK && m.side == 1, "default side");
			pmm_trials_free(t);
		}
		remove(bad);
	}
}

int main(void)
{
	static check_step *const steps[] = {test_zigzag_logic, test_rudder_servo, test_convergence,
					    test_esso_readings, test_stopping, test_trials_file};
	return check_run(CHECK_STEPS(steps));
}
