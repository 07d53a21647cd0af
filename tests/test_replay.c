/* Replay (issue 16): a record that pmm itself simulated (every integration
 * step written, rudder and heading in degrees through the channel map) is
 * reproduced to the integration tolerance, and its standard measures are
 * the simulator's own (zig-zag overshoots, turning advance and tactical
 * diameter); with Gaussian measurement noise and sensor offsets added to a
 * 1 Hz record, the error measures are what the noise and offsets make them
 * (the mean heading error is minus the compass offset, the RMS the root sum
 * of squares, within stated bounds); a bad record is refused with where and
 * why. */
#include "check.h"
#include "noise.h"
#include "simcase.h"
#include "tmpdir.h"

#include <pmm/replay.h>
#include <pmm/sim.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ESSO PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv"
#define DEG (M_PI / 180.0)

static pmm_sim_ship *deep_ship(void)
{
	pmm_model *m = NULL;
	pmm_error err = {0};
	CHECK(pmm_model_read(ESSO, &m, &err) == PMM_OK, "%s", err.text);
	if (!m)
		return NULL;
	pmm_sim_ship *s = test_sim_ship(m, 0);
	pmm_model_free(m);
	return s;
}

/* Writes the history of r as a record: noise sd (psi deg, r deg/s, u and v
 * m/s, x and y m) and offsets of the compass and the rate gyro; every
 * sample when every is set, else one per second. */
static int write_record(const char *path, const pmm_sim_result *r, double rate, int every, double sd_psi,
			double off_psi, double sd_r, double off_r, double sd_uv, double sd_xy)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return -1;
	fprintf(f, "# a record written by tests/test_replay.c\n# scale = full\n# h/T = 11.9\n"
		   "# channel rudder = delta deg\n# channel psi = heading deg\n# channel r = r deg/s\n"
		   "t,delta,rate,u,v,r,heading,x0,y0\n");
	unsigned long st = 12345;
	double next = 0.0;
	for (size_t i = 0; i < r->nsample; i++) {
		const pmm_sim_sample *p = &r->sample[i];
		if (!every && p->t < next)
			continue;
		next = floor(p->t) + 1.0;
		fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p->t, p->delta / DEG, rate,
			p->u + sd_uv * test_gauss(&st), p->v + sd_uv * test_gauss(&st), p->r / DEG + off_r + sd_r * test_gauss(&st),
			p->psi / DEG + off_psi + sd_psi * test_gauss(&st), p->x + sd_xy * test_gauss(&st),
			p->y + sd_xy * test_gauss(&st));
	}
	return fclose(f);
}

/* Sails s through manoeuvre m into sim and reads back the record of it that
 * write_record writes to path (every sample when every is set; noise: its sd
 * and offset arguments in order), each step a check. Returns the record, or
 * NULL with sim freed. */
static pmm_record *recorded(const pmm_sim_ship *s, const pmm_sim_config *c, const pmm_sim_manoeuvre *m,
			    pmm_sim_result *sim, const char *path, int every, const double noise[6])
{
	CHECK(pmm_sim_run(s, c, m, sim) == PMM_OK, "%s", sim->message);
	CHECK(write_record(path, sim, 1.0, every, noise[0], noise[1], noise[2], noise[3], noise[4], noise[5]) == 0,
	      "write");
	pmm_record *rec = NULL;
	pmm_error err = {0};
	CHECK(pmm_replay_record_read(path, &rec, &err) == PMM_OK, "read: %s", err.text);
	if (!rec)
		pmm_sim_result_free(sim);
	return rec;
}

static double measure(const pmm_replay *r, const char *name, int predicted)
{
	for (size_t i = 0; i < r->nmeasure; i++)
		if (!strcmp(r->predicted[i].name, name))
			return predicted ? r->predicted[i].value : r->measured[i].value;
	return NAN;
}

static void test_exact(const char *dir, pmm_sim_ship *s, int kind)
{
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	c.record_dt = -1.0; /* every step: the inputs are exactly piecewise linear between samples */
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, kind);
	if (kind == PMM_SIM_TURN)
		m.heading_end = 200.0;
	pmm_sim_result sim;
	pmm_sim_result_init(&sim);
	char path[600];
	snprintf(path, sizeof path, "%s/exact-%d.csv", dir, kind);
	const double exact[6] = {0};
	pmm_record *rec = recorded(s, &c, &m, &sim, path, 1, exact);
	if (!rec)
		return;
	CHECK(rec->full_scale == 1 && rec->h_T == 11.9 && rec->ch[PMM_REC_RATE] && !rec->ch[PMM_REC_PROPELLER],
	      "metadata");
	pmm_replay r;
	pmm_sim_config_default(&c);
	CHECK(pmm_replay_run(s, &c, rec, &r) == PMM_OK, "replay: %s", r.sim.message);
	printf("%s replay of its own record (%zu samples): heading RMS %.2g deg, position max %.2g m\n",
	       pmm_sim_kind_name(kind), r.n, r.err[PMM_RQ_HEADING].rms, r.err[PMM_RQ_POSITION].max);
	CHECK(r.n == rec->n, "every sample");
	CHECK(r.err[PMM_RQ_HEADING].max < 1e-6, "heading %g deg", r.err[PMM_RQ_HEADING].max);
	CHECK(r.err[PMM_RQ_YAW_RATE].max < 1e-7, "yaw rate %g deg/s", r.err[PMM_RQ_YAW_RATE].max);
	CHECK(r.err[PMM_RQ_SPEED].max < 1e-8, "speed %g m/s", r.err[PMM_RQ_SPEED].max);
	CHECK(r.err[PMM_RQ_POSITION].max < 1e-5 && r.pos_end < 1e-5, "position %g m", r.err[PMM_RQ_POSITION].max);
	if (kind == PMM_SIM_ZIGZAG) {
		CHECK(!strcmp(r.kind, "zigzag starboard first"), "kind %s", r.kind);
		for (int k = 1; k <= 3; k++) {
			char name[32];
			snprintf(name, sizeof name, "overshoot %d", k);
			CHECK_NEAR(measure(&r, name, 1), pmm_sim_result_get(&sim, name), 1e-6);
			CHECK_NEAR(measure(&r, name, 0), pmm_sim_result_get(&sim, name), 1e-6);
		}
		CHECK(r.nseg >= 4, "a segment per rudder order (%zu)", r.nseg);
	} else {
		CHECK(!strcmp(r.kind, "turn"), "kind %s", r.kind);
		CHECK_REL(measure(&r, "advance", 0), pmm_sim_result_get(&sim, "advance"), 1e-9);
		CHECK_REL(measure(&r, "tactical diameter", 0), pmm_sim_result_get(&sim, "tactical diameter"), 1e-9);
		CHECK_REL(measure(&r, "tactical diameter", 1), pmm_sim_result_get(&sim, "tactical diameter"), 1e-6);
	}
	pmm_replay_free(&r);
	pmm_replay_record_free(rec);
	pmm_sim_result_free(&sim);
}

static void test_noise(const char *dir, pmm_sim_ship *s)
{
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	c.record_dt = 0.25;
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, PMM_SIM_ZIGZAG);
	pmm_sim_result sim;
	pmm_sim_result_init(&sim);
	char path[600];
	snprintf(path, sizeof path, "%s/noisy.csv", dir);
	const double sd_psi = 0.1, off_psi = 0.5, sd_r = 0.005, off_r = 0.002, sd_uv = 0.02, sd_xy = 2.0;
	const double noise[6] = {sd_psi, off_psi, sd_r, off_r, sd_uv, sd_xy};
	pmm_record *rec = recorded(s, &c, &m, &sim, path, 0, noise);
	if (!rec)
		return;
	/* the noisy initial state is where the replay starts: take the true one */
	rec->ch[PMM_REC_U][0] = sim.sample[0].u;
	rec->ch[PMM_REC_V][0] = rec->ch[PMM_REC_R][0] = rec->ch[PMM_REC_PSI][0] = 0.0;
	rec->ch[PMM_REC_X][0] = rec->ch[PMM_REC_Y][0] = 0.0;
	pmm_replay r;
	pmm_sim_config_default(&c);
	CHECK(pmm_replay_run(s, &c, rec, &r) == PMM_OK, "replay: %s", r.sim.message);
	const pmm_replay_error *e = r.err;
	printf("noisy 1 Hz record: heading mean %.3f RMS %.3f deg; yaw rate mean %.4f RMS %.4f deg/s; "
	       "speed RMS %.4f m/s; position RMS %.2f m\n", e[PMM_RQ_HEADING].mean, e[PMM_RQ_HEADING].rms,
	       e[PMM_RQ_YAW_RATE].mean, e[PMM_RQ_YAW_RATE].rms, e[PMM_RQ_SPEED].rms, e[PMM_RQ_POSITION].rms);
	/* predicted - measured = -(offset + noise): the rudder is sampled at 1 Hz, so the
	 * prediction itself is off by a little (the servo's kinks fall between samples) */
	CHECK(fabs(e[PMM_RQ_HEADING].mean + off_psi) < 0.05, "heading bias %g", e[PMM_RQ_HEADING].mean);
	double rss = sqrt(off_psi * off_psi + sd_psi * sd_psi);
	CHECK(fabs(e[PMM_RQ_HEADING].rms - rss) < 0.1 * rss, "heading RMS %g against %g", e[PMM_RQ_HEADING].rms, rss);
	double rss_r = sqrt(off_r * off_r + sd_r * sd_r);
	CHECK(fabs(e[PMM_RQ_YAW_RATE].rms - rss_r) < 0.25 * rss_r, "yaw rate RMS %g against %g",
	      e[PMM_RQ_YAW_RATE].rms, rss_r);
	/* U = hypot(u, v) of noisy u, v: the noise of u mostly */
	CHECK(fabs(e[PMM_RQ_SPEED].rms - sd_uv) < 0.25 * sd_uv, "speed RMS %g", e[PMM_RQ_SPEED].rms);
	/* the distance between the tracks: Rayleigh, RMS sqrt(2) sd */
	CHECK(fabs(e[PMM_RQ_POSITION].rms - sqrt(2.0) * sd_xy) < 0.25 * sqrt(2.0) * sd_xy, "position RMS %g",
	      e[PMM_RQ_POSITION].rms);
	/* the overshoots from the noisy heading stay within a few noise sd of the true ones */
	CHECK(fabs(measure(&r, "overshoot 1", 0) - pmm_sim_result_get(&sim, "overshoot 1")) < 4 * sd_psi * 1.5,
	      "measured overshoot 1 %g against %g", measure(&r, "overshoot 1", 0),
	      pmm_sim_result_get(&sim, "overshoot 1"));
	CHECK(fabs(measure(&r, "overshoot 1", 1) - pmm_sim_result_get(&sim, "overshoot 1")) < 0.05,
	      "predicted overshoot 1 %g against %g", measure(&r, "overshoot 1", 1),
	      pmm_sim_result_get(&sim, "overshoot 1"));
	pmm_replay_free(&r);
	pmm_replay_record_free(rec);
	pmm_sim_result_free(&sim);
}

static void bad(const char *dir, const char *name, const char *text, int code, const char *says)
{
	char path[600];
	snprintf(path, sizeof path, "%s/%s.csv", dir, name);
	if (test_write_text(path, text) != 0)
		return;
	pmm_record *rec = NULL;
	pmm_error err = {0};
	int st = pmm_replay_record_read(path, &rec, &err);
	CHECK(st == code && !rec && strstr(err.text, says), "%s: %d %s", name, st, err.text);
	pmm_replay_record_free(rec);
}

static void test_bad(const char *dir)
{
	bad(dir, "no-time", "delta,u,rate\n0,1,1\n0,1,1\n", PMM_ENOTFOUND, "no time column");
	bad(dir, "no-u", "t,delta,rate\n0,0,1\n1,0,1\n", PMM_EDATA, "no u channel");
	bad(dir, "back", "t,delta,u,rate\n0,0,1,1\n1,0,1,1\n0.5,0,1,1\n", PMM_EDATA, "time must increase");
	bad(dir, "unit", "# channel rudder = delta furlong\nt,delta,u,rate\n0,0,1,1\n1,0,1,1\n", PMM_EPARSE,
	    "unknown angle unit 'furlong'");
	bad(dir, "both", "t,delta,u,rate,n\n0,0,1,1,2\n1,0,1,1,2\n", PMM_EDATA, "exactly one of");
	bad(dir, "scale", "# scale = huge\nt,delta,u,rate\n0,0,1,1\n1,0,1,1\n", PMM_EPARSE, "expected full or model");
}

int main(void)
{
	char dir[512];
	if (test_tmpdir_make(dir, sizeof dir, "replay"))
		return 1;
	pmm_sim_ship *s = deep_ship();
	if (s) {
		test_exact(dir, s, PMM_SIM_ZIGZAG);
		test_exact(dir, s, PMM_SIM_TURN);
		test_noise(dir, s);
	}
	test_bad(dir);
	pmm_sim_ship_free(s);
	test_tmpdir_remove(dir);
	return CHECK_DONE();
}
