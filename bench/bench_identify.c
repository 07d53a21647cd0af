/* Benchmark of replay and identification (issue 16): a 30-minute full-scale
 * record at 1 Hz (1801 samples) of the Esso Osaka deep-water model sailing
 * a rudder sequence (10 deg either side, reversed every 150 s, with the
 * servo's 2.33 deg/s), noise added (heading 0.1 deg, yaw rate 0.01 deg/s,
 * u and v 0.02 m/s, position 2 m). Replays of the record per second (goal:
 * one replay in under 5 ms), and the identification of 10 coefficients from
 * a start 20 % off (goal: under 2 s on one core). Run it with taskset -c 1.
 * Usage: bench_identify [MODEL]. */
#include <pmm/identify.h>
#include <pmm/replay.h>
#include <pmm/sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

static double gauss(unsigned long *state)
{
	double u[2];
	for (int k = 0; k < 2; k++) {
		*state = *state * 6364136223846793005UL + 1442695040888963407UL;
		u[k] = ((double)(*state >> 11) + 0.5) / 9007199254740992.0;
	}
	return sqrt(-2.0 * log(u[0])) * cos(2.0 * M_PI * u[1]);
}

/* The record's inputs, its truth replayed, then the noise. */
static pmm_record *make_record(const pmm_sim_ship *s, double U)
{
	const size_t n = 1801;
	pmm_record *rec = calloc(1, sizeof *rec);
	rec->n = n;
	rec->full_scale = 1;
	rec->h_T = NAN;
	static const int ch[] = { PMM_REC_TIME, PMM_REC_RUDDER, PMM_REC_RATE, PMM_REC_U, PMM_REC_V, PMM_REC_R,
				  PMM_REC_PSI, PMM_REC_X, PMM_REC_Y };
	for (size_t k = 0; k < sizeof ch / sizeof ch[0]; k++)
		rec->ch[ch[k]] = calloc(n, sizeof(double));
	const double deg = M_PI / 180.0;
	for (size_t i = 0; i < n; i++) {
		/* amidships for 30 s, then 10 deg to one side and the other,
		 * reversed every 150 s at the servo rate */
		double t = (double)i, d = 0.0;
		if (t >= 30.0) {
			long k = (long)((t - 30.0) / 150.0);
			double since = t - 30.0 - 150.0 * (double)k, to = k % 2 ? 10.0 : -10.0;
			d = k == 0 ? fmax(to, -2.33 * since) : to > 0 ? fmin(to, -10.0 + 2.33 * since)
								      : fmax(to, 10.0 - 2.33 * since);
		}
		rec->ch[PMM_REC_TIME][i] = t;
		rec->ch[PMM_REC_RUDDER][i] = d * deg;
		rec->ch[PMM_REC_RATE][i] = 1.0;
		rec->ch[PMM_REC_U][i] = U;
	}
	pmm_sim_config c;
	pmm_sim_config_default(&c);
	pmm_replay r;
	if (pmm_replay_run(s, &c, rec, &r) != PMM_OK) {
		fprintf(stderr, "bench_identify: the truth does not sail the record: %s\n", r.sim.message);
		exit(1);
	}
	unsigned long g = 3;
	for (size_t i = 0; i < n; i++) {
		const pmm_sim_sample *p = &r.pred[i];
		double e = i ? 1.0 : 0.0;
		rec->ch[PMM_REC_U][i] = p->u + e * 0.02 * gauss(&g);
		rec->ch[PMM_REC_V][i] = p->v + e * 0.02 * gauss(&g);
		rec->ch[PMM_REC_R][i] = p->r + e * 0.01 * deg * gauss(&g);
		rec->ch[PMM_REC_PSI][i] = p->psi + e * 0.1 * deg * gauss(&g);
		rec->ch[PMM_REC_X][i] = p->x + e * 2.0 * gauss(&g);
		rec->ch[PMM_REC_Y][i] = p->y + e * 2.0 * gauss(&g);
	}
	pmm_replay_free(&r);
	return rec;
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "testdata/esso-osaka/models/esso-osaka-exchanged.csv";
	pmm_model *m = NULL, *start = NULL;
	pmm_error err = {0};
	size_t c;
	pmm_sim_ship *s = NULL;
	if (pmm_model_read(path, &m, &err) || pmm_model_read(path, &start, &err) ||
	    pmm_model_find(m, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-9, &c) || pmm_sim_ship_new(m, c, &s, &err))
		return bench_fail("bench_identify", path, err.text);
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(s, &in);
	pmm_record *rec = make_record(s, in.U0 * sqrt(in.scale));
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	pmm_replay r;
	long n = 0;
	double t0 = bench_wall(), c0 = bench_cpu(), t;
	do {
		pmm_replay_run(s, &cfg, rec, &r);
		n++;
		t = bench_wall() - t0;
		if (t < 1.0)
			pmm_replay_free(&r);
	} while (t < 1.0);
	printf("replay of a 30-min 1 Hz full-scale record (%zu samples), rtol %g: %.3f ms each wall, %.3f ms CPU "
	       "(%ld runs, %ld steps, %ld RHS evaluations each)\n", rec->n, cfg.rtol, 1e3 * t / n,
	       1e3 * (bench_cpu() - c0) / n, n, r.sim.nsteps, r.sim.nrhs);
	pmm_replay_free(&r);
	pmm_identify_opts o;
	pmm_identify_opts_default(&o);
	pmm_identify_parse_terms("N:r N:v Y:v Y:r N:d Y:d N:r|r| Y:v|v| N:vvr Y:vvr", &o, &err);
	for (size_t j = 0; j < o.nterm; j++) {
		const pmm_coef *cf = pmm_model_find_coef(start, c, o.eq[j], &o.term[j]);
		pmm_coef x = *cf;
		x.value *= j % 2 ? 0.8 : 1.2;
		x.note = NULL;
		pmm_model_set_coef(start, c, o.eq[j], &x);
	}
	pmm_identify_result res;
	const pmm_record *recs[1] = { rec };
	t0 = bench_wall();
	c0 = bench_cpu();
	int st = pmm_identify_run(start, c, &cfg, recs, 1, NULL, 0, &o, &res, NULL, &err);
	t = bench_wall() - t0;
	double tc = bench_cpu() - c0;
	if (st) {
		fprintf(stderr, "bench_identify: %s\n", err.text);
		return 1;
	}
	double worst = 0.0;
	for (size_t j = 0; j < o.nterm; j++) {
		const pmm_coef *cf = pmm_model_find_coef(m, c, o.eq[j], &o.term[j]);
		worst = fmax(worst, fabs(res.b[j] - cf->value) / res.se[j]);
	}
	printf("identification of %zu coefficients (start 20 %% off, rtol %g): %.3f s wall, %.3f s CPU, %zu iterations, "
	       "chi2 per residual %.3f, largest |estimate - truth| %.2f se\n", o.nterm, o.rtol, t, tc, res.niter,
	       res.chi2_after / (double)res.nresid, worst);
	pmm_identify_result_free(&res);
	pmm_replay_record_free(rec);
	pmm_sim_ship_free(s);
	pmm_model_free(start);
	pmm_model_free(m);
	return 0;
}
