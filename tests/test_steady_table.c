/* Steady-force tables (docs/campaign-format.md, "Steady-force tables"): a
 * static run given by its means must give the result a constant log of the
 * same means gives, run by run and in the fitted coefficients.
 *
 * The reference is the log path itself: two campaigns of the same static
 * drift and rudder runs, one with constant logs, one with a runs list of the
 * same means. With means whose partial sums are exact in binary (multiples
 * of 1/64 N, angles in rad as multiples of 1/64), the log's window mean is
 * the logged value exactly, so the two must agree bit for bit; with decimal
 * values the log's mean is a rounded sum of 180 samples and they agree to
 * that rounding (a few 1e-16 relative). The standard error of a mean with an
 * sd and a sample count is checked against sd / sqrt(n) by hand, and bad
 * table input against its message, line and column. */
#include <pmm/pmm.h>

#include "check.h"
#include "tmpdir.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NRUN 9
#define NSAMP 200

static char dir[512];

static const char ship[] =
	"[ship]\nlpp = 8.125\nbeam = 1.325\ndraught = 0.545\nmass = 4875.7\nradius_of_gyration = 2.03125\n"
	"rho = 1000\n";

/* The test points: static drift (A) at five angles, static rudder (B) at
 * four, at U = 0.625 m/s; angles in rad. */
struct point {
	char mode;
	double beta, delta, X, Y, N;
};

/* Forces of a linear model Y = q L^2 (Y'v v' + Y'd d), N likewise, X a
 * constant and v v term, rounded to `step` (1/64 N for exact sums). */
static void make_points(struct point *pt, double U, double step, double angle_step)
{
	const double q = 0.5 * 1000 * U * U, L = 8.125;
	for (int i = 0; i < NRUN; i++) {
		struct point *p = &pt[i];
		p->mode = i < 5 ? 'A' : 'B';
		p->beta = i < 5 ? (i - 2) * 4 * angle_step : 0;
		p->delta = i < 5 ? 0 : ((i - 5) < 2 ? -(i - 4) : (i - 6)) * 12 * angle_step;
		double v = -sin(p->beta), d = p->delta;
		double X = q * L * L * (-0.0015 + 0.0012 * v * v), Y = q * L * L * (-0.0242 * v + 0.0052 * d);
		double N = q * L * L * L * (-0.0069 * v - 0.0025 * d);
		p->X = step > 0 ? round(X / step) * step : X;
		p->Y = step > 0 ? round(Y / step) * step : Y;
		p->N = step > 0 ? round(N / step) * step : N;
	}
}

static int write_text(const char *name, const char *text)
{
	char path[1024];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	return test_write_text(path, text);
}

static int write_campaign(const char *name, const char *runs, const char *extra)
{
	char text[2048];
	snprintf(text, sizeof text, "[campaign]\nruns = %s\n%s\n%s", runs, extra ? extra : "", ship);
	return write_text(name, text);
}

/* Constant logs of the points and their runs list; the table runs list of
 * the same means (forces scaled by force_unit: 1 N or 1000 for kN). */
static int write_both(const struct point *pt, double U, const char *tag, int with_sd)
{
	char path[1024], list[64];
	snprintf(list, sizeof list, "log-%s.csv", tag);
	snprintf(path, sizeof path, "%s/%s", dir, list);
	FILE *rl = fopen(path, "w");
	snprintf(path, sizeof path, "%s/table-%s.csv", dir, tag);
	FILE *rt = fopen(path, "w");
	if (!rl || !rt)
		return -1;
	fprintf(rl, "id,file,mode,h_T,speed [m/s],drift [rad],rudder [rad]\n");
	fprintf(rt, "# a report's steady-force table\nid,mode,h_T,speed [m/s],drift [rad],rudder [rad],X [N],Y [N],"
		    "N [N*m],sd_X [N],sd_Y [N],sd_N [N*m],samples,file\n");
	for (int i = 0; i < NRUN; i++) {
		const struct point *p = &pt[i];
		char log[64];
		snprintf(log, sizeof log, "%s-%d.csv", tag, i);
		snprintf(path, sizeof path, "%s/%s", dir, log);
		FILE *f = fopen(path, "w");
		if (!f)
			return -1;
		fprintf(f, "time,U,psi,delta,X,Y,N\n");
		for (int k = 0; k < NSAMP; k++)
			fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", 0.1 * k, U, p->beta, p->delta, p->X,
				p->Y, p->N);
		fclose(f);
		fprintf(rl, "R%d,%s,%c,11.9,%.17g,%.17g,%.17g\n", i, log, p->mode, U, p->beta, p->delta);
		if (with_sd)
			fprintf(rt, "R%d,%c,11.9,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0.2,0.25,1.5,180,\n", i, p->mode, U,
				p->beta, p->delta, p->X, p->Y, p->N);
		else
			fprintf(rt, "R%d,%c,11.9,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,,,,,\n", i, p->mode, U, p->beta,
				p->delta, p->X, p->Y, p->N);
	}
	fclose(rl);
	fclose(rt);
	char ini[64];
	snprintf(ini, sizeof ini, "log-%s.ini", tag);
	snprintf(path, sizeof path, "log-%s.csv", tag);
	if (write_campaign(ini, path, NULL))
		return -1;
	snprintf(ini, sizeof ini, "table-%s.ini", tag);
	snprintf(path, sizeof path, "table-%s.csv", tag);
	return write_campaign(ini, path, NULL);
}

static pmm_campaign *read_campaign(const char *name)
{
	char path[1024];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	int st = pmm_campaign_read(path, &c, &e);
	CHECK(st == PMM_OK, "%s: %s (line %ld)", name, e.text, e.line);
	return c;
}

static int analyse(const pmm_campaign *c, pmm_run_result *res)
{
	pmm_error e = {0};
	pmm_run_batch b = {.nthreads = 1, .res = res};
	int st = pmm_analysis_runs(c, &b, &e);
	CHECK(st == PMM_OK, "analysis: %s", e.text);
	return st;
}

/* |a - b| <= rel |b| (rel 0: identical). */
static int same(double a, double b, double rel)
{
	return rel == 0 ? a == b : fabs(a - b) <= rel * fmax(fabs(b), 1e-300);
}

static void compare_results(const pmm_run_result *a, const pmm_run_result *b, double rel, const char *what)
{
	for (int i = 0; i < NRUN; i++) {
		const pmm_run_result *x = &a[i], *y = &b[i];
		CHECK(x->mode == y->mode && x->h_T == y->h_T, "%s run %d: mode/depth", what, i);
		CHECK(same(x->U, y->U, rel) && same(x->Fn, y->Fn, rel), "%s run %d: U %.17g vs %.17g", what, i, x->U, y->U);
		CHECK(same(x->beta, y->beta, rel) && same(x->delta, y->delta, rel) && x->eta == y->eta,
		      "%s run %d: beta %.17g vs %.17g, delta %.17g vs %.17g", what, i, x->beta, y->beta, x->delta, y->delta);
		CHECK(same(x->motion.speed_const, y->motion.speed_const, rel) &&
			      same(x->motion.yaw_const, y->motion.yaw_const, rel),
		      "%s run %d: motion", what, i);
		CHECK(x->flags == y->flags && x->inertia_removed == y->inertia_removed &&
			      x->inertia_included == y->inertia_included,
		      "%s run %d: flags %u vs %u", what, i, x->flags, y->flags);
		const pmm_component *cx[3] = {&x->X, &x->Y, &x->N}, *cy[3] = {&y->X, &y->Y, &y->N};
		for (int k = 0; k < 3; k++) {
			CHECK(same(cx[k]->mean, cy[k]->mean, rel), "%s run %d %c': mean %.17g vs %.17g", what, i, "XYN"[k],
			      cx[k]->mean, cy[k]->mean);
			/* a constant log's sd is 0, or a rounding residue (below 1e-15 of the mean) */
			CHECK(cx[k]->sd == cy[k]->sd || (rel > 0 && fabs(cx[k]->sd - cy[k]->sd) <= 1e-14 * fabs(cy[k]->mean)),
			      "%s run %d %c': sd %.17g vs %.17g", what, i, "XYN"[k], cx[k]->sd, cy[k]->sd);
			CHECK(cx[k]->in == cy[k]->in && cx[k]->out == cy[k]->out, "%s run %d %c': components", what, i,
			      "XYN"[k]);
			/* the trend of a constant log: 0, or a rounding residue of its sums */
			CHECK(rel == 0 ? cx[k]->trend == cy[k]->trend && cx[k]->trend_significant == cy[k]->trend_significant
				       : fabs(cx[k]->trend - cy[k]->trend) <= 1e-12,
			      "%s run %d %c': trend %.3g vs %.3g", what, i, "XYN"[k], cx[k]->trend, cy[k]->trend);
		}
	}
}

/* The fit of one equation on the steady rows of both sets of results. */
static void compare_fits(const pmm_campaign *c, const pmm_run_result *a, const pmm_run_result *b, int eq,
			 double rel, const char *what)
{
	pmm_term terms[3];
	size_t p = 0;
	pmm_error e = {0};
	CHECK(pmm_structure_parse_terms(eq == PMM_EQ_X ? "0 vv dd" : "v d vvv", terms, 3, &p, &e) == PMM_OK, "terms");
	pmm_regress_result *fit[2] = {NULL, NULL};
	const pmm_run_result *res[2] = {a, b};
	for (int s = 0; s < 2; s++) {
		pmm_design *d = pmm_design_new(eq, terms, p);
		pmm_rows_opts ro;
		pmm_design_rows_default(&ro);
		double h, fn;
		pmm_condition_of_run(&res[s][0], &h, &fn);
		int st = pmm_design_add_runs(d, c, res[s], NRUN, h, fn, &ro, NULL, NULL, &e);
		CHECK(st == PMM_OK && d->n == NRUN, "%s: rows (%s)", what, e.text);
		pmm_regress_input in = {.n = d->n, .p = d->p, .X = d->X, .y = d->y, .names = (const char *const *)d->name,
					.has_intercept = eq == PMM_EQ_X, .intercept_col = 0};
		st = pmm_regress_dense(&in, &fit[s], &e);
		CHECK(st == PMM_OK, "%s: fit (%s)", what, e.text);
		pmm_design_free(d);
	}
	/* decimal values: relative to the largest coefficient (a term the model
	 * lacks fits to a rounding residue about 0) */
	double big = 0;
	for (size_t j = 0; fit[0] && j < p; j++)
		big = fmax(big, fabs(fit[0]->coef[j].value));
	for (size_t j = 0; fit[0] && fit[1] && j < p; j++) {
		CHECK(rel == 0 ? fit[0]->coef[j].value == fit[1]->coef[j].value
			       : fabs(fit[0]->coef[j].value - fit[1]->coef[j].value) <= rel * big,
		      "%s %c %s: %.17g vs %.17g", what, "XYN"[eq], fit[0]->coef[j].name, fit[0]->coef[j].value,
		      fit[1]->coef[j].value);
		if (rel == 0)
			CHECK(fit[0]->coef[j].se == fit[1]->coef[j].se && fit[0]->coef[j].t == fit[1]->coef[j].t,
			      "%s %c %s: se/t differ", what, "XYN"[eq], fit[0]->coef[j].name);
	}
	if (fit[0] && fit[1] && rel == 0)
		CHECK(fit[0]->rss == fit[1]->rss && fit[0]->f == fit[1]->f, "%s %c: rss/F differ", what, "XYN"[eq]);
	pmm_regress_result_free(fit[0]);
	pmm_regress_result_free(fit[1]);
}

static void identity(const char *tag, double U, double step, double angle_step, double rel)
{
	struct point pt[NRUN];
	make_points(pt, U, step, angle_step);
	CHECK(write_both(pt, U, tag, 0) == 0, "write %s", tag);
	char a[64], b[64];
	snprintf(a, sizeof a, "log-%s.ini", tag);
	snprintf(b, sizeof b, "table-%s.ini", tag);
	pmm_campaign *cl = read_campaign(a), *ct = read_campaign(b);
	if (!cl || !ct)
		goto done;
	CHECK(!pmm_run_is_table(&cl->run[0]) && pmm_run_is_table(&ct->run[0]), "table runs recognised");
	pmm_run_result rl[NRUN], rt[NRUN];
	if (analyse(cl, rl) || analyse(ct, rt))
		goto done;
	compare_results(rt, rl, rel, tag);
	for (int eq = 0; eq < 3; eq++)
		compare_fits(ct, rt, rl, eq, rel ? 1e-12 : 0, tag);
	/* the uncertainty's perturbed analysis: a gain of Y and an offset of the
	 * speed move a table's means as they move a log's samples */
	pmm_run_perturbation p = {0};
	p.gain[PMM_CH_Y] = 0.5;
	p.offset[PMM_CH_SPEED] = 0.125;
	for (int i = 0; i < NRUN; i++) {
		pmm_run_log *ll = NULL, *lt = NULL;
		pmm_error e = {0};
		pmm_run_result x, y;
		CHECK(pmm_analysis_log_read(cl, &cl->run[i], &ll, &e) == PMM_OK, "log read");
		CHECK(pmm_analysis_log_read(ct, &ct->run[i], &lt, &e) == PMM_OK, "table 'log' read: %s", e.text);
		if (ll && lt && pmm_analysis_run_log(cl, &cl->run[i], ll, &p, &x, &e) == PMM_OK &&
		    pmm_analysis_run_log(ct, &ct->run[i], lt, &p, &y, &e) == PMM_OK) {
			CHECK(same(y.U, x.U, rel) && same(y.Y.mean, x.Y.mean, rel) && same(y.N.mean, x.N.mean, rel),
			      "%s run %d perturbed: U %.17g vs %.17g, Y' %.17g vs %.17g", tag, i, y.U, x.U, y.Y.mean,
			      x.Y.mean);
		} else {
			CHECK(0, "perturbed analysis: %s", e.text);
		}
		pmm_analysis_log_free(ll);
		pmm_analysis_log_free(lt);
	}
done:
	pmm_campaign_free(cl);
	pmm_campaign_free(ct);
}

/* sd and samples: se_mean = sd' / sqrt(n), sd' = sd / (1/2 rho U^2 L^2). */
static void standard_errors(void)
{
	struct point pt[NRUN];
	const double U = 0.5848;
	make_points(pt, U, 0, 1.0 / 64);
	CHECK(write_both(pt, U, "sd", 1) == 0, "write sd");
	pmm_campaign *c = read_campaign("table-sd.ini");
	pmm_run_result res[NRUN];
	if (!c || analyse(c, res)) {
		pmm_campaign_free(c);
		return;
	}
	const double q = 0.5 * 1000 * U * U, L = 8.125;
	CHECK_REL(res[3].Y.sd, 0.25 / (q * L * L), 1e-15);
	CHECK_REL(res[3].Y.se_mean, 0.25 / (q * L * L) / sqrt(180.0), 1e-15);
	CHECK_REL(res[3].N.se_mean, 1.5 / (q * L * L * L) / sqrt(180.0), 1e-15);
	CHECK_REL(res[3].X.se_mean, 0.2 / (q * L * L) / sqrt(180.0), 1e-15);
	CHECK(res[3].nused == 180, "samples %zu", res[3].nused);
	CHECK(res[3].note[0] == '\0', "no note with sd and samples: %s", res[3].note);
	pmm_campaign_free(c);
}

/* Primed values, kN, and an sd without a unit in a [run] section. */
static void primed_and_units(void)
{
	const double U = 0.625, q = 0.5 * 1000 * U * U, L = 8.125;
	char text[2048];
	snprintf(text, sizeof text,
		 "id,mode,h_T,speed,drift,X',Y',N',sd_Y',samples,X [kN],Y [kN],N [kN*m],sd_Y\n"
		 "P1,A,11.9,%.17g,8,-0.0015,0.0042,0.0012,0.0001,100,,,,\n"
		 "K1,A,11.9,%.17g,8,,,,,,-0.25,1.5,-4,0.003\n",
		 U, U);
	write_text("mixed.csv", text);
	write_campaign("mixed.ini", "mixed.csv", NULL);
	write_text("section.ini", "[campaign]\n[ship]\nlpp = 8.125\nbeam = 1.325\ndraught = 0.545\nmass = 4875.7\n"
				  "[run S1]\nmode = B\nh_T = 11.9\nspeed = 0.625\nrudder = 10\nsd_Y = 0.01\n"
				  "X = -0.25 kN\nY = 1.5 kN\nN = -4000 N*m\nsamples = 4\n");
	pmm_campaign *c = read_campaign("mixed.ini");
	pmm_run_result res[2];
	if (c && pmm_analysis_run(c, &c->run[0], &res[0], NULL) == PMM_OK &&
	    pmm_analysis_run(c, &c->run[1], &res[1], NULL) == PMM_OK) {
		CHECK(res[0].X.mean == -0.0015 && res[0].Y.mean == 0.0042 && res[0].N.mean == 0.0012,
		      "primed means as given");
		CHECK(res[0].Y.se_mean == 0.0001 / 10 && res[0].X.se_mean == 0, "primed se %.17g", res[0].Y.se_mean);
		CHECK_REL(res[1].Y.mean, 1500 / (q * L * L), 1e-15);
		CHECK_REL(res[1].N.mean, -4000 / (q * L * L * L), 1e-15);
		CHECK_REL(res[1].Y.sd, 3 / (q * L * L), 1e-15); /* sd_Y without a unit: kN, its force's */
		CHECK_REL(res[1].beta, 8 * M_PI / 180, 1e-15);
	}
	pmm_campaign_free(c);
	c = read_campaign("section.ini");
	if (c && pmm_analysis_run(c, &c->run[0], &res[0], NULL) == PMM_OK) {
		CHECK_REL(res[0].Y.sd, 10 / (q * L * L), 1e-15); /* 0.01 kN */
		CHECK_REL(res[0].Y.se_mean, 10 / (q * L * L) / 2, 1e-15);
		CHECK_REL(res[0].delta, 10 * M_PI / 180, 1e-15);
	}
	pmm_campaign_free(c);
}

/* Bad input: the code, the line, the column and the words of the message. */
static void bad(const char *what, const char *runs, int code, long line, long column, const char *words)
{
	write_text("bad.csv", runs);
	write_campaign("bad.ini", "bad.csv", NULL);
	char path[1024];
	snprintf(path, sizeof path, "%s/bad.ini", dir);
	pmm_campaign *c = NULL;
	pmm_error e = {0};
	int st = pmm_campaign_read(path, &c, &e);
	CHECK(st == code, "%s: code %d, expected %d (%s)", what, st, code, e.text);
	CHECK(e.line == line && e.column == column, "%s: line %ld column %ld, expected %ld, %ld (%s)", what, e.line,
	      e.column, line, column, e.text);
	CHECK(strstr(e.text, words) != NULL, "%s: '%s' lacks '%s'", what, e.text, words);
	CHECK(strstr(e.file, "bad.csv") != NULL, "%s: file '%s'", what, e.file);
	pmm_campaign_free(c);
}

static void bad_input(void)
{
	bad("not a force unit", "id,mode,h_T,speed,X [N],Y [deg],N [N*m]\nR1,A,2,0.5,1,2,3\n", PMM_EPARSE, 1, 6,
	    "'deg' is a unit of angle, not of force: Y takes N, kN, kgf");
	bad("a force unit for the moment", "id,mode,h_T,speed,X [N],Y [N],N [kN]\nR1,A,2,0.5,1,2,3\n", PMM_EPARSE, 1,
	    7, "'kN' is a unit of force, not of moment");
	bad("a unit on a primed value", "id,mode,h_T,speed,X' [N],Y',N'\nR1,A,2,0.5,1,2,3\n", PMM_EPARSE, 1, 5,
	    "X' is non-dimensional");
	bad("both X and X'", "id,mode,h_T,speed,X [N],Y,N,X'\nR1,A,2,0.5,1,2,3,0.001\n", PMM_EPARSE, 2, 8,
	    "both X and X' are given");
	bad("a force row of a dynamic mode", "id,mode,h_T,speed,frequency,Y,N,X\nR1,C,2,0.5,0.4,2,3,1\n", PMM_EDATA, 2,
	    6, "mode C (pure sway), a dynamic mode, but gives steady forces");
	bad("neither a file nor forces", "id,mode,h_T,speed,file,X,Y,N\nR1,A,2,0.5,,,,\n", PMM_EDATA, 2, 5,
	    "has neither a log (file) nor steady forces");
	bad("a file and forces", "id,mode,h_T,speed,file,X,Y,N\nR1,A,2,0.5,r.csv,1,2,3\n", PMM_EDATA, 2, 6,
	    "gives both a log (file) and steady forces");
	bad("a missing force", "id,mode,h_T,speed,X,Y,N\nR1,A,2,0.5,1,2,\n", PMM_EDATA, 2, 5,
	    "gives steady forces without N");
	bad("an sd of the other kind", "id,mode,h_T,speed,X,Y,N,sd_Y'\nR1,A,2,0.5,1,2,3,0.1\n", PMM_EDATA, 2, 5,
	    "gives Y with sd_Y'");
	bad("a bad sample count", "id,mode,h_T,speed,X,Y,N,samples\nR1,A,2,0.5,1,2,3,1.5\n", PMM_EPARSE, 2, 8,
	    "a whole number >= 1");
	bad("text for a force", "id,mode,h_T,speed,X,Y,N\nR1,A,2,0.5,1,two,3\n", PMM_EPARSE, 2, 6, "column 'Y'");
}

int main(void)
{
	if (test_tmpdir_make(dir, sizeof dir, "steady-table"))
		return 1;
	/* exact sums: bit for bit */
	identity("exact", 0.625, 1.0 / 64, 1.0 / 64, 0);
	/* decimal values: to the rounding of the log's 180-sample sums */
	identity("decimal", 0.5848, 0, 0.0174533, 1e-14);
	standard_errors();
	primed_and_units();
	bad_input();
	if (getenv("PMM_KEEP_TMP"))
		printf("scratch folder kept: %s\n", dir);
	else
		test_tmpdir_remove(dir);
	return CHECK_DONE();
}
