/* Benchmark of the manoeuvre simulator: full-scale 35 deg turning circles
 * of the Esso Osaka model (exchanged reading, deep water), to 360 deg of
 * heading change, at a relative tolerance of 1e-8, on one core: turning
 * circles per second, with right-hand-side evaluations and steps per
 * circle; also the 20/20 zig-zag. The goal is 10 000 circles/s
 * (scipy's solve_ivp RK45 at rtol 1e-8: about 70/s, 750 evaluations).
 * Usage: bench_sim [MODEL] [SECONDS]. */
#include <pmm/sim.h>

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

static int bench(const pmm_sim_ship *s, const pmm_sim_config *c, int kind, int stepper,
		 double seconds)
{
	pmm_sim_config cfg = *c;
	cfg.stepper = stepper;
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, kind);
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	long n = 0;
	double t0 = bench_wall(), t;
	do {
		for (int i = 0; i < 100; i++, n++)
			if (pmm_sim_run(s, &cfg, &m, &r) != PMM_OK) {
				fprintf(stderr, "bench_sim: %s\n", r.message);
				return 1;
			}
		t = bench_wall() - t0;
	} while (t < seconds);
	printf("%-7s %-6s rtol %g: %9.0f per second (%.2f us each), %ld RHS evaluations, %ld steps; "
	       "advance %.2f m, overshoot 1 %.4f deg\n",
	       pmm_sim_kind_name(kind), stepper == PMM_SIM_RKF45 ? "rkf45" : stepper == PMM_SIM_RKCK ? "rkck" : "rk8pd",
	       cfg.rtol, n / t, 1e6 * t / n, r.nrhs, r.nsteps, pmm_sim_result_get(&r, "advance"),
	       pmm_sim_result_get(&r, "overshoot 1"));
	pmm_sim_result_free(&r);
	return 0;
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "testdata/esso-osaka/models/esso-osaka-exchanged.csv";
	double seconds = argc > 2 ? atof(argv[2]) : 1.0;
	pmm_model *m;
	pmm_error err = {0};
	if (pmm_model_read(path, &m, &err))
		return bench_fail("bench_sim", path, err.text);
	size_t c;
	pmm_sim_ship *s;
	if (pmm_model_find(m, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-9, &c) ||
	    pmm_sim_ship_new(m, c, &s, &err)) {
		fprintf(stderr, "bench_sim: no deep-water ship in %s\n", path);
		return 1;
	}
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	printf("Esso Osaka (exchanged reading), h/T 11.9, full scale, 35 deg starboard turn to 360 deg\n");
	int st = bench(s, &cfg, PMM_SIM_TURN, PMM_SIM_RK8PD, seconds);
	st |= bench(s, &cfg, PMM_SIM_TURN, PMM_SIM_RKF45, seconds);
	st |= bench(s, &cfg, PMM_SIM_TURN, PMM_SIM_RKCK, seconds);
	st |= bench(s, &cfg, PMM_SIM_ZIGZAG, PMM_SIM_RK8PD, seconds);
	pmm_sim_ship_free(s);
	pmm_model_free(m);
	return st;
}
