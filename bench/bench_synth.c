/* Benchmark: synthesis throughput of pmm synth in samples per second on one
 * core, for the full Esso Osaka model (deep water, labels exchanged):
 *  - in memory: pmm_synth_run of a yaw-with-drift run (mechanism kinematics,
 *    every term of the model, the inertia, noise on every channel);
 *  - to disk: pmm_synth_write of the shipped plan's campaign (expansion,
 *    synthesis, number formatting and writing of 228 logs), both at exact
 *    (shortest round-trip) numbers and at the plan's 5 digits.
 * Usage: bench_synth [SOURCE_DIR [million samples]]. Without SOURCE_DIR it
 * looks for testdata/ from the source root, the build folder or bench/.
 * Each figure is the best of 5 repeats (CLOCK_MONOTONIC). */
#include <pmm/synth.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench.h"

#define REPEATS 5

static const char *source_dir(int argc, char **argv)
{
	static const char *const tries[] = {".", "..", "../.."};
	if (argc > 1)
		return argv[1];
	for (size_t i = 0; i < sizeof tries / sizeof tries[0]; i++) {
		char p[512];
		snprintf(p, sizeof p, "%s/testdata/esso-osaka/plan.ini", tries[i]);
		if (access(p, R_OK) == 0)
			return tries[i];
	}
	return NULL;
}

static double bench_memory(const pmm_model *m, const pmm_synth_plan *plan, size_t n)
{
	size_t ci;
	pmm_model_compiled *c = NULL;
	if (pmm_model_find(m, 11.9, 0.0655, PMM_REGIME_AHEAD, 1e-6, &ci) != PMM_OK ||
	    pmm_model_compile(m, ci, PMM_MODEL_NO_OVERLAY, &c) != PMM_OK)
		return NAN;
	pmm_synth_setup s = {.model = c, .ship = plan->ship, .U0 = 0.5848, .include_inertia = 1,
			     .prop_rate = 8.0};
	pmm_synth_ship_complete(&s.ship);
	for (int i = 1; i < PMM_CH_COUNT; i++)
		s.noise[i] = 1e-3;
	pmm_synth_motion mo = {.mode = 'D', .speed = 0.5848, .drift = 0.1, .eta = 1.0,
			       .sway_amplitude = 0.12, .omega = 0.3768, .ramp = 16.7};
	double *buf = malloc(n * PMM_CH_COUNT * sizeof *buf), *ch[PMM_CH_COUNT];
	for (int i = 0; i < PMM_CH_COUNT; i++)
		ch[i] = buf + (size_t)i * n;
	double best = INFINITY;
	for (int r = 0; r < REPEATS && buf; r++) {
		double t0 = bench_wall();
		pmm_synth_run(&s, &mo, 10.0, n, 1234 + (uint64_t)r, ch);
		best = fmin(best, bench_wall() - t0);
	}
	free(buf);
	pmm_model_compiled_free(c);
	return (double)n / best;
}

static double bench_disk(const pmm_model *m, pmm_synth_plan *plan, int digits, double *mb)
{
	char dir[] = "/tmp/pmm-bench-synth-XXXXXX";
	if (!mkdtemp(dir))
		return NAN;
	plan->digits = digits;
	pmm_synth_summary sum = {0};
	double best = INFINITY;
	for (int r = 0; r < REPEATS; r++) {
		pmm_error e = {0};
		double t0 = bench_wall();
		if (pmm_synth_write(m, "bench", plan, dir, &sum, &e) != PMM_OK) {
			fprintf(stderr, "bench_synth: %s\n", e.text);
			break;
		}
		best = fmin(best, bench_wall() - t0);
	}
	char cmd[128];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "bench_synth: could not remove %s\n", dir);
	*mb = sum.nbytes / 1e6;
	return (double)sum.nsamples / best;
}

int main(int argc, char **argv)
{
	const char *src = source_dir(argc, argv);
	double mega = argc > 2 ? atof(argv[2]) : 1.0;
	if (!src || !(mega > 0)) {
		fprintf(stderr, "usage: bench_synth [SOURCE_DIR [million samples]]\n");
		return 2;
	}
	char mp[600], pp[600];
	snprintf(mp, sizeof mp, "%s/testdata/esso-osaka/models/esso-osaka-exchanged.csv", src);
	snprintf(pp, sizeof pp, "%s/testdata/esso-osaka/plan.ini", src);
	pmm_model *m = NULL;
	pmm_synth_plan *plan = NULL;
	pmm_error e = {0};
	if (pmm_model_read(mp, &m, &e) != PMM_OK || pmm_synth_plan_read(pp, &plan, &e) != PMM_OK) {
		fprintf(stderr, "bench_synth: %s: %s\n", e.file, e.text);
		pmm_model_free(m);
		return 1;
	}
	size_t n = (size_t)(mega * 1e6);
	double mem = bench_memory(m, plan, n);
	printf("pmm_synth_run (yaw with drift, all channels, noise): %.3g samples/s (%zu samples)\n",
	       mem, n);
	double mb5, mbx;
	double d5 = bench_disk(m, plan, 5, &mb5);
	double dx = bench_disk(m, plan, 0, &mbx);
	printf("pmm_synth_write (shipped Esso Osaka plan, 5 digits): %.3g samples/s (%.2f MB)\n", d5, mb5);
	printf("pmm_synth_write (shipped Esso Osaka plan, exact):    %.3g samples/s (%.2f MB)\n", dx, mbx);
	pmm_synth_plan_free(plan);
	pmm_model_free(m);
	return 0;
}
