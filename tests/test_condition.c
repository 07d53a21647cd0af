/* The test-condition rules (pmm/condition.h, docs/campaign-format.md "Test
 * conditions"): runs grouped by depth and nominal speed within
 * group_tolerance whatever their order, U0 the mean nominal speed of a group
 * and the key Fn = U0 / sqrt(g Lpp) to 1e-4 (closed form), runs of a named
 * condition taking its depth and speed, the measured speed judged against the
 * nominal within speed_tolerance, and eta = (n/n0)(U0/U) (the definition of
 * docs/simulation.md) for a pooled run. */
#include "check.h"
#include "tmpdir.h"

#include <pmm/condition.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static char dir[512];

static pmm_campaign *read_campaign(const char *name, const char *text, pmm_error *err)
{
	char path[600];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *f = fopen(path, "w");
	if (!f)
		return NULL;
	fputs("[ship]\nlpp = 2 m\nbeam = 0.3 m\ndraught = 0.1 m\nmass = 40 kg\n", f);
	fputs(text, f);
	fclose(f);
	pmm_campaign *c = NULL;
	memset(err, 0, sizeof *err);
	pmm_campaign_read(path, &c, err);
	return c;
}

static const char *run_text(char *buf, size_t size, const char *id, double h_T, double speed)
{
	snprintf(buf, size, "[run %s]\nfile = %s.csv\nmode = A\nh_T = %g\nspeed = %g m/s\n", id, id, h_T, speed);
	return buf;
}

/* nominal speeds 1.000, 1.004, 0.996 and 1.5, 1.505 at h/T 10, 1.0 at h/T 1.5 */
static const struct {
	const char *id;
	double h_T, speed;
} runs[] = {{"a", 10, 1.000}, {"b", 10, 1.5}, {"c", 10, 1.004}, {"d", 1.5, 1.0}, {"e", 10, 0.996},
	    {"f", 10, 1.505}};
enum { NRUNS = sizeof runs / sizeof *runs };

static void test_grouping(int reverse)
{
	char text[4096] = "", one[256];
	for (int i = 0; i < NRUNS; i++) {
		int k = reverse ? NRUNS - 1 - i : i;
		strcat(text, run_text(one, sizeof one, runs[k].id, runs[k].h_T, runs[k].speed));
	}
	pmm_error err = {0};
	pmm_campaign *c = read_campaign(reverse ? "rev.ini" : "fwd.ini", text, &err);
	CHECK(c != NULL, "read: %s", err.text);
	if (!c)
		return;
	CHECK(c->ncond == 3, "%zu conditions, expected 3", c->ncond);
	const pmm_run *a = pmm_campaign_find_run(c, "a"), *b = pmm_campaign_find_run(c, "b");
	const pmm_run *cc = pmm_campaign_find_run(c, "c"), *d = pmm_campaign_find_run(c, "d");
	const pmm_run *e = pmm_campaign_find_run(c, "e"), *f = pmm_campaign_find_run(c, "f");
	CHECK(a->cond == cc->cond && a->cond == e->cond, "1.0, 1.004, 0.996 in one condition");
	CHECK(b->cond == f->cond && b->cond != a->cond, "1.5, 1.505 in another");
	CHECK(d->cond != a->cond && d->cond != b->cond, "h/T 1.5 apart");
	const pmm_test_condition *t = &c->cond[a->cond];
	CHECK_NEAR(t->speed, (1.000 + 1.004 + 0.996) / 3, 1e-12);
	CHECK_NEAR(t->Fn, round(t->speed / sqrt(9.80665 * 2.0) * 1e4) / 1e4, 1e-15);
	CHECK_NEAR(c->cond[b->cond].speed, (1.5 + 1.505) / 2, 1e-12);
	CHECK(t->nrun == 3 && c->cond[b->cond].nrun == 2 && c->cond[d->cond].nrun == 1, "run counts");
	/* the conditions in the order of their first run */
	CHECK(c->run[0].cond == 0, "the first run's condition comes first");
	char label[200];
	pmm_campaign_condition_label(c, 10, t->Fn, label, sizeof label);
	CHECK(!strcmp(label, "h/T 10 Fn 0.2258"), "label '%s'", label);
	pmm_campaign_free(c);
}

static void test_named(void)
{
	pmm_error err = {0};
	pmm_campaign *c = read_campaign("named.ini",
		"[conditions]\nspeed_tolerance = 1 %\ngroup_tolerance = 0.005\n"
		"[condition deep]\nh_T = 10\nspeed = 1.0 m/s\npropeller_rate = 10 rps\npool = yes\n"
		"[run p]\nfile = p.csv\nmode = B\ncondition = deep\nspeed = 0.8 m/s\npropeller_rate = 12 rps\n"
		"[run q]\nfile = q.csv\nmode = A\ncondition = deep\n"
		"[run r]\nfile = r.csv\nmode = A\nh_T = 10\nspeed = 1.004 m/s\n"
		"[run s]\nfile = s.csv\nmode = A\nh_T = 10\nspeed = 1.006 m/s\n", &err);
	CHECK(c != NULL, "read: %s", err.text);
	if (!c)
		return;
	CHECK_NEAR(c->conditions.speed_tolerance, 0.01, 1e-15);
	CHECK_NEAR(c->conditions.group_tolerance, 0.005, 1e-15);
	const pmm_run *p = pmm_campaign_find_run(c, "p"), *q = pmm_campaign_find_run(c, "q");
	const pmm_run *r = pmm_campaign_find_run(c, "r"), *s = pmm_campaign_find_run(c, "s");
	CHECK(p->cond == 0 && q->cond == 0 && r->cond == 0, "p, q by name, r by its depth and speed");
	CHECK(s->cond == 1 && c->ncond == 2, "s (0.6 %% off U0) in a condition of its own");
	CHECK(q->h_T == 10 && q->speed == 1.0, "q takes the condition's h_T %g and speed %g", q->h_T, q->speed);
	pmm_run_result res;
	memset(&res, 0, sizeof res);
	res.U = 0.8 * 1.005;
	res.prop_rate = NAN;
	res.eta = 1;
	CHECK(pmm_run_condition_apply(c, p, &res, 1, &err) == PMM_OK, "apply: %s", err.text);
	/* eta = (n/n0)(U0/U) with the nominal n = 12 rps, n0 = 10 rps, U0 = 1 m/s */
	CHECK_NEAR(res.eta, 12.0 / 10.0 * (1.0 / (0.8 * 1.005)), 1e-14);
	CHECK_NEAR(res.prop_rate, 12.0, 0);
	CHECK(res.cond_h_t == 10 && res.cond_fn == c->cond[0].Fn, "the key");
	CHECK(pmm_condition_has_run(&res, 10, c->cond[0].Fn) && !pmm_condition_has_run(&res, 10, c->cond[1].Fn),
	      "membership by the key");
	/* a logged propeller channel overrides the nominal rate */
	res.prop_rate = 11.0;
	CHECK(pmm_run_condition_apply(c, p, &res, 1, &err) == PMM_OK, "apply: %s", err.text);
	CHECK_NEAR(res.eta, 11.0 / 10.0 * (1.0 / (0.8 * 1.005)), 1e-14);
	/* 1.2 % off the nominal against speed_tolerance 1 %: refused, both speeds named */
	res.U = 0.8 * 1.012;
	CHECK(pmm_run_condition_apply(c, p, &res, 1, &err) == PMM_EDATA, "speed 1.2 %% off");
	CHECK(strstr(err.text, "run 'p'") && strstr(err.text, "0.8096 m/s") && strstr(err.text, "nominal 0.8 m/s"),
	      "message: %s", err.text);
	CHECK(pmm_run_condition_apply(c, p, &res, 0, &err) == PMM_OK, "unchecked (a perturbed analysis)");
	char label[200];
	pmm_campaign_condition_label(c, 10, c->cond[0].Fn, label, sizeof label);
	CHECK(!strcmp(label, "deep (h/T 10, Fn 0.2258)"), "label '%s'", label);
	pmm_campaign_free(c);
}

static void test_refused(void)
{
	static const struct {
		const char *text, *want;
	} bad[] = {
		{"[condition x]\nh_T = 10\nspeed = 1\n[run a]\nfile = a.csv\nmode = A\ncondition = x\nspeed = 0.9\n",
		 "run 'a': nominal speed 0.9 m/s, but its condition 'x' has U0 = 1 m/s"},
		{"[condition x]\nh_T = 10\nspeed = 1\n[run a]\nfile = a.csv\nmode = A\ncondition = x\nh_T = 2\n",
		 "run 'a': h_T 2, but its condition 'x' has h_T 10"},
		{"[condition x]\nh_T = 10\nspeed = 1\npool = yes\n[run a]\nfile = a.csv\nmode = A\ncondition = x\n",
		 "[condition x] has pool = yes and needs propeller_rate"},
		{"[condition x]\nh_T = 10\nspeed = 1\npropeller_rate = 9\n[run a]\nfile = a.csv\nmode = A\n"
		 "condition = x\neta = 1.1\npropeller_rate = 9\n", "run 'a' gives both eta and propeller_rate"},
		{"[condition x]\nh_T = 10\n[run a]\nfile = a.csv\nmode = A\ncondition = x\n",
		 "[condition x] needs a positive speed"},
		{"[condition x]\nh_T = 10\nspeed = 1\n[condition x]\nh_T = 2\n", "section [condition x] is given twice"},
		{"[conditions]\nspeed_tol = 1\n", "unknown key 'speed_tol' in [conditions]"},
		{"[condition  ]\nh_T = 10\n", "a [condition] section needs a name"},
		{"[condition x]\nh_T = 10\nspeed = 1\ncolour = red\n", "unknown key 'colour' in [condition x]"},
		{"[conditions]\ngroup_tolerance = 0.00001\n[run a]\nfile = a.csv\nmode = A\nh_T = 10\nspeed = 1.0\n"
		 "[run b]\nfile = b.csv\nmode = A\nh_T = 10\nspeed = 1.00002\n", "have one key (h/T 10, Fn 0.2258)"},
	};
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		pmm_error err = {0};
		pmm_campaign *c = read_campaign("bad.ini", bad[i].text, &err);
		CHECK(!c && strstr(err.text, bad[i].want), "case %zu: '%s', expected '%s'", i, err.text, bad[i].want);
		pmm_campaign_free(c);
	}
}

int main(void)
{
	if (test_tmpdir_make(dir, sizeof dir, "condition"))
		return 1;
	test_grouping(0);
	test_grouping(1);
	test_named();
	test_refused();
	test_tmpdir_remove(dir);
	return CHECK_DONE();
}
