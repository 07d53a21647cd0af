/* Allocation failure, in the manner of jansson's test_chaos: this program is
 * linked with -Wl,--wrap for malloc, calloc, realloc, strdup, fopen and
 * fdopen (tests/CMakeLists.txt), so every such call of libpmm goes through
 * the wrappers below, which fail the N-th call. A small case is cut into
 * steps: the readers (two model files, the plan, the campaign with its runs
 * list and logs), the campaign fit, the simulator (a turn) and the synth
 * writer. Each step gets its inputs without failures and is then run for
 * every N from 1 until it makes fewer than N calls. The independent
 * reference is the step run once without failures:
 *  - a step that meets the failure returns PMM_ENOMEM (PMM_EIO where fopen
 *    failed), with a message and no output object;
 *  - a step that succeeds all the same gives exactly the reference numbers
 *    (a failure may only be absorbed where the result cannot change);
 *  - a failed synth leaves the campaign of the reference run byte for byte
 *    and no temporary folder (no half output);
 *  - nothing leaks: `make test-sanitize` runs this under LeakSanitizer.
 * Allocations inside GSL, libcsv and libc's own calls are not counted. */
#include "check.h"
#include "tmpdir.h"

#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/model.h>
#include <pmm/sim.h>
#include <pmm/synth.h>

#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PMM_SOURCE_DIR
#define PMM_SOURCE_DIR "."
#endif

/* ---- the failing allocator ---- */

static atomic_long chaos_calls;    /* counted calls while armed */
static atomic_long chaos_fail_at;  /* the call that fails; 0: none */
static atomic_int chaos_armed;
static atomic_long chaos_injected; /* failures injected so far */

static int chaos_fail(void)
{
	if (!atomic_load(&chaos_armed))
		return 0;
	long n = atomic_fetch_add(&chaos_calls, 1) + 1;
	if (n != atomic_load(&chaos_fail_at))
		return 0;
	atomic_fetch_add(&chaos_injected, 1);
	errno = ENOMEM;
	return 1;
}

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
char *__real_strdup(const char *s);
FILE *__real_fopen(const char *path, const char *mode);
FILE *__real_fdopen(int fd, const char *mode);

void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
char *__wrap_strdup(const char *s);
FILE *__wrap_fopen(const char *path, const char *mode);
FILE *__wrap_fdopen(int fd, const char *mode);

void *__wrap_malloc(size_t n)
{
	return chaos_fail() ? NULL : __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size)
{
	return chaos_fail() ? NULL : __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n)
{
	return chaos_fail() ? NULL : __real_realloc(p, n);
}

char *__wrap_strdup(const char *s)
{
	return chaos_fail() ? NULL : __real_strdup(s);
}

FILE *__wrap_fopen(const char *path, const char *mode)
{
	return chaos_fail() ? NULL : __real_fopen(path, mode);
}

FILE *__wrap_fdopen(int fd, const char *mode)
{
	return chaos_fail() ? NULL : __real_fdopen(fd, mode);
}

/* Runs with the N-th counted call failing (0: none). */
static void arm(long n)
{
	atomic_store(&chaos_calls, 0);
	atomic_store(&chaos_fail_at, n);
	atomic_store(&chaos_injected, 0);
	atomic_store(&chaos_armed, 1);
}

static void disarm(void)
{
	atomic_store(&chaos_armed, 0);
}

/* ---- the case ---- */

/* What a step gives, to compare with its reference run. */
struct outcome {
	double coef[3][PMM_FIT_MAX_TERMS];
	size_t ncoef[3];
	double advance, transfer;
	size_t nrun, ncond;
};

/* The inputs, made without failures. */
struct ctx {
	char scratch[512], camp_ini[700], small_dir[600], small_ref[700];
	pmm_model *model4, *esso;
	pmm_synth_plan *plan;
	pmm_campaign *c;
};

/* The plan, cut to a small case: 2 propulsion ratios x 5 drift angles,
 * 8 s at 10 Hz. */
static void small_plan(pmm_synth_plan *p)
{
	p->static_duration = 8.0;
	p->ngrid = 1;
	pmm_synth_grid *g = &p->grid[0];
	g->eta.n = 2;
	g->eta.v[0] = 0.5;
	g->eta.v[1] = 1.5;
	g->drift.n = 5;
	for (size_t i = 0; i < 5; i++)
		g->drift.v[i] = (-20.0 + 10.0 * (double)i) * M_PI / 180.0;
}

/* A failed step must say so with a memory or open error and a message, and
 * give no object. */
static void check_failure(const char *step, long n, int st, const pmm_error *e, const void *obj)
{
	CHECK(atomic_load(&chaos_injected) > 0, "%s: failed without an injected failure: %d %s", step, st,
	      e->text);
	CHECK(st == PMM_ENOMEM || st == PMM_EIO, "%s, call %ld: status %d (%s) for a failed allocation",
	      step, n, st, e->text);
	CHECK(e->text[0] != '\0', "%s, call %ld: no message", step, n);
	CHECK(obj == NULL, "%s, call %ld: an output object beside the error", step, n);
}

/* The end of an armed call (after arm(n)): disarms, then checks a failure
 * by check_failure. Returns 1 when the call succeeded. */
static int armed_ok(const char *step, long n, int st, const pmm_error *e, const void *obj)
{
	disarm();
	if (st == PMM_OK)
		return 1;
	check_failure(step, n, st, e, obj);
	return 0;
}

static int temp_left(const char *parent)
{
	DIR *d = opendir(parent);
	struct dirent *e;
	int left = 0;
	while (d && (e = readdir(d)))
		left |= strstr(e->d_name, ".synth-") != NULL;
	if (d)
		closedir(d);
	return left;
}

/* ---- the steps: each runs armed, frees what it made, fills o ---- */

static int step_model(struct ctx *cx, long n, struct outcome *o, const char *path)
{
	pmm_error e = {0};
	pmm_model *m = NULL;
	arm(n);
	int st = pmm_model_read(path, &m, &e);
	if (armed_ok("model read", n, st, &e, m))
		o->ncond = pmm_model_condition_count(m);
	pmm_model_free(m);
	return st;
}

static int step_model4(struct ctx *cx, long n, struct outcome *o)
{
	return step_model(cx, n, o, PMM_SOURCE_DIR "/testdata/table2/model-4.csv");
}

static int step_esso(struct ctx *cx, long n, struct outcome *o)
{
	return step_model(cx, n, o, PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv");
}

static int step_plan(struct ctx *cx, long n, struct outcome *o)
{
	pmm_error e = {0};
	pmm_synth_plan *p = NULL;
	arm(n);
	int st = pmm_synth_plan_read(PMM_SOURCE_DIR "/testdata/table2/plan.ini", &p, &e);
	if (armed_ok("plan read", n, st, &e, p))
		o->nrun = p->ngrid;
	pmm_synth_plan_free(p);
	return st;
}

static int step_campaign(struct ctx *cx, long n, struct outcome *o)
{
	pmm_error e = {0};
	pmm_campaign *c = NULL;
	arm(n);
	int st = pmm_campaign_read(cx->camp_ini, &c, &e);
	if (armed_ok("campaign read", n, st, &e, c))
		o->nrun = c->nrun;
	pmm_campaign_free(c);
	return st;
}

static int step_fit(struct ctx *cx, long n, struct outcome *o)
{
	pmm_error e = {0};
	pmm_campaign_fit *f = NULL;
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.nthreads = 1;
	arm(n);
	int st = pmm_campaign_fit_run(cx->c, &fo, &f, &e);
	if (armed_ok("campaign fit", n, st, &e, f)) {
		for (size_t i = 0; i < pmm_model_condition_count(f->model); i++) {
			const pmm_condition *cd = pmm_model_condition(f->model, i);
			for (int eq = 0; eq < 3; eq++)
				for (size_t k = 0; k < cd->ncoef[eq] && o->ncoef[eq] < PMM_FIT_MAX_TERMS; k++)
					o->coef[eq][o->ncoef[eq]++] = cd->coef[eq][k].value;
		}
	}
	pmm_campaign_fit_free(f);
	return st;
}

static int step_sim(struct ctx *cx, long n, struct outcome *o)
{
	pmm_error e = {0};
	pmm_sim_ship *ship = NULL;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	pmm_sim_manoeuvre man;
	pmm_sim_manoeuvre_default(&man, PMM_SIM_TURN);
	man.heading_end = 90.0;
	arm(n);
	int st = pmm_sim_ship_new(cx->esso, 0, &ship, &e);
	if (st == PMM_OK) {
		st = pmm_sim_run(ship, &cfg, &man, &r);
		disarm();
		if (st != PMM_OK)
			CHECK(atomic_load(&chaos_injected) > 0 && st == PMM_ENOMEM && r.message[0],
			      "sim run, call %ld: %d %s", n, st, r.message);
	} else {
		disarm();
		check_failure("sim ship", n, st, &e, ship);
	}
	o->advance = pmm_sim_result_get(&r, "advance");
	o->transfer = pmm_sim_result_get(&r, "transfer");
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(ship);
	return st;
}

/* The writer: a failure leaves the reference run's campaign, byte for byte,
 * and no temporary folder. */
static int step_synth(struct ctx *cx, long n, struct outcome *o)
{
	pmm_error e = {0};
	pmm_synth_summary sum = {0};
	arm(n);
	int st = pmm_synth_write(cx->model4, "model-4.csv", cx->plan, cx->small_dir, &sum, &e);
	armed_ok("synth write", n, st, &e, NULL);
	o->nrun = sum.nruns;
	if (n > 0) {
		static const char *const files[] = {"campaign.ini", "runs.csv", "runs/h1.5-A01.csv"};
		for (size_t i = 0; i < 3; i++) {
			char a[800], b[800];
			snprintf(a, sizeof a, "%s/%s", cx->small_dir, files[i]);
			snprintf(b, sizeof b, "%s/%s", cx->small_ref, files[i]);
			CHECK(test_same_file(a, b), "synth, call %ld: %s changed or went", n, files[i]);
		}
		CHECK(!temp_left(cx->scratch), "synth, call %ld: a temporary folder left", n);
	}
	return st;
}

static int same_outcome(const struct outcome *a, const struct outcome *b)
{
	if (a->nrun != b->nrun || a->ncond != b->ncond)
		return 0;
	if (!(a->advance == b->advance || (isnan(a->advance) && isnan(b->advance))) ||
	    !(a->transfer == b->transfer || (isnan(a->transfer) && isnan(b->transfer))))
		return 0;
	for (int eq = 0; eq < 3; eq++) {
		if (a->ncoef[eq] != b->ncoef[eq])
			return 0;
		for (size_t k = 0; k < a->ncoef[eq]; k++)
			if (a->coef[eq][k] != b->coef[eq][k])
				return 0;
	}
	return 1;
}

/* Runs a step without failures (the reference), then with the N-th call
 * failing for every N it makes. */
static void chaos(const char *name, int (*step)(struct ctx *, long, struct outcome *), struct ctx *cx)
{
	struct outcome ref, got;
	memset(&ref, 0, sizeof ref);
	int st = step(cx, 0, &ref);
	long calls = atomic_load(&chaos_calls);
	CHECK(st == PMM_OK, "%s: the reference run failed (%d)", name, st);
	if (st != PMM_OK)
		return;
	long failures = 0, absorbed = 0, n;
	for (n = 1; n <= calls; n++) {
		memset(&got, 0, sizeof got);
		st = step(cx, n, &got);
		if (st == PMM_OK) {
			absorbed++;
			CHECK(same_outcome(&got, &ref), "%s: call %ld failed, the step succeeded with other numbers",
			      name, n);
		} else {
			failures++;
		}
		if (check_failed_ > 20)
			break;
	}
	printf("%-14s %5ld calls: %5ld failures reported, %3ld absorbed with the same result\n", name, calls,
	       failures, absorbed);
	CHECK(failures > 0 && n > calls, "%s: not every call was failed", name);
}

static void snapshot(const char *from, const char *to)
{
	char cmd[4096];
	snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -R '%s' '%s'", to, from, to);
	CHECK(system(cmd) == 0, "cannot copy %s", from);
}

int main(void)
{
	static struct ctx cx;
	if (test_tmpdir_make(cx.scratch, sizeof cx.scratch, "chaos") != 0)
		return 1;
	char camp_dir[600];
	snprintf(camp_dir, sizeof camp_dir, "%s/camp", cx.scratch);
	snprintf(cx.camp_ini, sizeof cx.camp_ini, "%s/campaign.ini", camp_dir);
	snprintf(cx.small_dir, sizeof cx.small_dir, "%s/small", cx.scratch);
	snprintf(cx.small_ref, sizeof cx.small_ref, "%s/small.ref", cx.scratch);
	/* the inputs, made once without failures */
	pmm_error e = {0};
	int st = pmm_model_read(PMM_SOURCE_DIR "/testdata/table2/model-4.csv", &cx.model4, &e);
	if (st == PMM_OK)
		st = pmm_model_read(PMM_SOURCE_DIR "/testdata/esso-osaka/models/esso-osaka-exchanged.csv",
				    &cx.esso, &e);
	if (st == PMM_OK)
		st = pmm_synth_plan_read(PMM_SOURCE_DIR "/testdata/table2/plan.ini", &cx.plan, &e);
	if (st == PMM_OK) {
		small_plan(cx.plan);
		st = pmm_synth_write(cx.model4, "model-4.csv", cx.plan, camp_dir, NULL, &e);
	}
	if (st == PMM_OK)
		st = pmm_campaign_read(cx.camp_ini, &cx.c, &e);
	if (st == PMM_OK)
		st = pmm_synth_write(cx.model4, "model-4.csv", cx.plan, cx.small_dir, NULL, &e);
	CHECK(st == PMM_OK, "the case: %s", e.text);
	if (st == PMM_OK) {
		snapshot(cx.small_dir, cx.small_ref);
		chaos("model read", step_model4, &cx);
		chaos("model read 2", step_esso, &cx);
		chaos("plan read", step_plan, &cx);
		chaos("campaign read", step_campaign, &cx);
		chaos("campaign fit", step_fit, &cx);
		chaos("simulation", step_sim, &cx);
		chaos("synth write", step_synth, &cx);
	}
	pmm_campaign_free(cx.c);
	pmm_synth_plan_free(cx.plan);
	pmm_model_free(cx.esso);
	pmm_model_free(cx.model4);
	test_tmpdir_done(cx.scratch);
	return CHECK_DONE();
}
