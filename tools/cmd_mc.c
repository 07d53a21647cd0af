/* pmm mc: how sure is the prediction? Fits a campaign (as pmm fit --all),
 * draws coefficient vectors from the fit's covariance or by bootstrap over
 * runs, sails the chosen manoeuvres with every draw on all cores, and
 * prints per condition, manoeuvre and measure the nominal value and the
 * distribution (mean, SD, 2.5 % and 97.5 % points), with the draws that
 * diverged counted. Progress on stderr for long runs. Also the helper that
 * the remedies command shares: reading and fitting a campaign. */
#include "commands.h"

#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/mc.h>
#include <pmm/report.h>
#include <pmm/uncertainty.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char usage_text[] =
	"Usage: pmm mc [OPTIONS] CAMPAIGN\n"
	"Monte Carlo confidence of the predicted manoeuvres: fit CAMPAIGN (as `pmm fit\n"
	"--all`), draw coefficient vectors from the fit, sail each manoeuvre with each\n"
	"draw and report the distribution of every measure (docs/uncertainty.md).\n"
	"\n"
	"  -M, --method M        covariance (default: multivariate normal from the\n"
	"                        estimates and s^2 (X'X)^-1 per equation, the static\n"
	"                        stage carried into the dynamic one) or bootstrap\n"
	"                        (runs resampled within each mode, refitted)\n"
	"      --measurement     covariance draws from the combined measurement\n"
	"                        covariance of `pmm uncertainty` (bias of the inputs in\n"
	"                        the campaign's [uncertainty] section plus precision)\n"
	"      --inputs FILE     with --measurement: an [uncertainty] file laid over\n"
	"                        the campaign's own\n"
	"  -n, --draws N         number of draws (default 1000)\n"
	"      --seed S          seed of the random streams (default 1)\n"
	"  -j, --threads N       threads (default: the online cores)\n"
	"  -d, --depth H_T       only this condition (default: every ahead condition; an\n"
	"                        astern block sails with its depth's ahead condition)\n"
	"  -m, --manoeuvre SPEC  turn:DEG (turning circle to 360 deg), zigzag:D/PSI or\n"
	"                        stop:DEG (crash stop with that rudder; the astern block\n"
	"                        at its fitted values); repeatable; default turn:35 and\n"
	"                        zigzag:20/20\n"
	"  -V, --speed KN        approach speed, kn at full scale (default: U0)\n"
	"      --procedure P     sequential (default) or joint (as pmm fit --all)\n"
	"      --rudder-rate R   rudder servo rate, deg/s full scale (2.33)\n"
	"  -t, --rtol TOL        integration tolerance (1e-8)\n"
	"  -f, --format FMT      csv (default: one table, header row first; the notes\n"
	"                        go to stderr; docs/outputs.md), text or markdown\n"
	"      --comments        csv: the assumptions and notes as '#' lines as well\n"
	"      --values FILE     also write every draw's measures to FILE (CSV, one row\n"
	"                        per draw and measure: h_T, manoeuvre, draw, measure,\n"
	"                        unit, value; empty where the draw did not complete)\n"
	"  -q, --quiet           no progress on stderr\n"
	"  -h, --help            this help\n"
	"\n"
	"Draws whose simulation diverges are counted per manoeuvre and left out of its\n"
	"statistics; the first one's message is printed. Exit status: 0 ok, 1 a failed\n"
	"computation, 2 bad usage or bad input.\n";


struct opts {
	const char *campaign, *values, *inputs;
	int measurement;
	int method, quiet, procedure, have_depth, comments;
	pmm_report_format fmt;
	double depth, speed_kn;
	pmm_mc_opts mc;
};

static int parse_manoeuvre(const char *arg, pmm_mc_opts *o)
{
	if (o->nman == PMM_MC_MAX_MANOEUVRES)
		return pmm_cli_usage_error("mc", "at most %d manoeuvres", PMM_MC_MAX_MANOEUVRES);
	pmm_sim_manoeuvre *m = &o->man[o->nman];
	double a, b;
	char tail;
	if (sscanf(arg, "turn:%lf%c", &a, &tail) == 1 && a > 0) {
		pmm_sim_manoeuvre_default(m, PMM_SIM_TURN);
		m->rudder = a;
	} else if (sscanf(arg, "zigzag:%lf/%lf%c", &a, &b, &tail) == 2 && a > 0 && b > 0) {
		pmm_sim_manoeuvre_default(m, PMM_SIM_ZIGZAG);
		m->rudder = a;
		m->psi = b;
	} else if (sscanf(arg, "stop:%lf%c", &a, &tail) == 1 && a >= 0 && a <= 90) {
		pmm_sim_manoeuvre_default(m, PMM_SIM_STOP);
		m->rudder = a;
	} else {
		return pmm_cli_usage_error("mc", "manoeuvre '%s': turn:DEG, zigzag:DELTA/PSI or stop:DEG", arg);
	}
	o->nman++;
	return 0;
}

static int num(const char *opt, const char *arg, double *v)
{
	return pmm_cli_number("mc", opt, arg, v);
}

static int option(struct opts *o, int ch, const char *arg, int *nman_default)
{
	long n;
	switch (ch) {
	case 'M':
		if ((o->method = pmm_mc_method_parse(arg)) < 0)
			return pmm_cli_usage_error("mc", "method '%s': covariance or bootstrap", arg);
		return 0;
	case 'n':
		if (pmm_cli_parse_int(arg, 1, 100000000, &n))
			return pmm_cli_usage_error("mc", "--draws: a whole number from 1");
		o->mc.ndraws = (size_t)n;
		return 0;
	case 'S':
		if (pmm_cli_parse_int(arg, 0, 2147483647L, &n))
			return pmm_cli_usage_error("mc", "--seed: a whole number >= 0");
		o->mc.seed = (uint64_t)n;
		return 0;
	case 'j':
		return pmm_cli_parse_threads("mc", arg, &o->mc.nthreads);
	case 'd': o->have_depth = 1; return num("--depth", arg, &o->depth);
	case 'm':
		if (*nman_default) {
			o->mc.nman = 0;
			*nman_default = 0;
		}
		return parse_manoeuvre(arg, &o->mc);
	case 'V': return num("--speed", arg, &o->speed_kn);
	case 'P':
		return pmm_cli_parse_procedure("mc", arg, &o->procedure);
	case 'v': o->values = arg; return 0;
	case 'C': o->comments = 1; return 0;
	case 'q': o->quiet = 1; return 0;
	case 'U': o->measurement = 1; return 0;
	case 'I': o->inputs = arg; return 0;
	default: return pmm_cli_sail_option("mc", ch, arg, usage_text, &o->fmt, &o->mc.cfg);
	}
}

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option lo[] = {
		{"method", required_argument, NULL, 'M'}, {"draws", required_argument, NULL, 'n'},
		{"seed", required_argument, NULL, 'S'}, {"threads", required_argument, NULL, 'j'},
		{"depth", required_argument, NULL, 'd'}, {"manoeuvre", required_argument, NULL, 'm'},
		{"speed", required_argument, NULL, 'V'}, {"procedure", required_argument, NULL, 'P'},
		{"rudder-rate", required_argument, NULL, PMM_CLI_SIM_RUDDER_RATE}, {"rtol", required_argument, NULL, 't'},
		{"format", required_argument, NULL, 'f'}, {"values", required_argument, NULL, 'v'},
		{"quiet", no_argument, NULL, 'q'}, {"help", no_argument, NULL, 'h'},
		{"comments", no_argument, NULL, 'C'},
		{"measurement", no_argument, NULL, 'U'}, {"inputs", required_argument, NULL, 'I'}, {NULL, 0, NULL, 0}};
	*o = (struct opts){.fmt = PMM_REPORT_CSV};
	pmm_mc_default(&o->mc);
	o->mc.nthreads = pmm_parallel_cores();
	int ch, nman_default = 1;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "M:n:j:d:m:V:t:f:qh", lo, NULL)) != -1) {
		int st = option(o, ch, optarg, &nman_default);
		if (st)
			return st;
	}
	if (pmm_cli_operands("mc", argc, argv, "one CAMPAIGN", &o->campaign, NULL))
		return PMM_EXIT_USAGE;
	if (o->speed_kn < 0)
		return pmm_cli_usage_error("mc", "--speed must be > 0");
	if (o->measurement && o->method == PMM_MC_BOOTSTRAP)
		return pmm_cli_usage_error("mc", "--measurement draws from a covariance: not with --method bootstrap");
	if (o->inputs && !o->measurement)
		return pmm_cli_usage_error("mc", "--inputs needs --measurement");
	return 0;
}

/* ---- progress ---- */

struct progress {
	double t0, last;
	const char *what;
};

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int show_progress(void *user, size_t done, size_t total)
{
	struct progress *p = user;
	double t = now();
	if (t - p->last < 0.5 && done < total)
		return 0;
	p->last = t;
	double el = t - p->t0, rate = done / (el > 0 ? el : 1e-9);
	fprintf(stderr, "\rpmm mc: %s: %zu/%zu draws (%.0f%%), %.0f/s, %.0f s left   ", p->what, done, total,
		100.0 * done / total, rate, (total - done) / (rate > 0 ? rate : 1));
	if (done == total)
		fputc('\n', stderr);
	return 0;
}

/* ---- output ---- */

static const char *kind_label(const pmm_sim_manoeuvre *m, char *buf, size_t size)
{
	if (m->kind == PMM_SIM_ZIGZAG)
		snprintf(buf, size, "zigzag %g/%g %s first", m->rudder, m->psi,
			 m->side > 0 ? "starboard" : "port");
	else if (m->kind == PMM_SIM_STOP)
		snprintf(buf, size, "stop %g", m->rudder);
	else
		snprintf(buf, size, "turn %g", m->rudder);
	return buf;
}

static void header(const struct opts *o)
{
	if (o->fmt == PMM_REPORT_CSV)
		printf("h/T,manoeuvre,measure,unit,nominal,mean,sd,q2.5,q97.5,n,nominal [L],mean [L],sd [L],"
		       "q2.5 [L],q97.5 [L]\n");
	else if (o->fmt == PMM_REPORT_MARKDOWN)
		printf("\n| h/T | manoeuvre | measure | unit | nominal | mean | SD | 2.5 %% | 97.5 %% | n |\n"
		       "|---|---|---|---|---|---|---|---|---|---|\n");
	else
		printf("\n%-5s %-13s %-26s %-6s %12s %12s %10s %12s %12s %7s\n", "h/T", "manoeuvre", "measure",
		       "unit", "nominal", "mean", "SD", "2.5 %", "97.5 %", "n");
}

static void rows(const struct opts *o, double ht, const pmm_mc_result *r)
{
	char k[64];
	for (size_t m = 0; m < r->nman; m++) {
		const pmm_mc_manoeuvre *M = &r->man[m];
		kind_label(&M->man, k, sizeof k);
		for (size_t j = 0; j < M->nmeasure; j++) {
			const pmm_mc_stat *s = &M->stat[j];
			if (o->fmt == PMM_REPORT_CSV) {
				pmm_number_put(stdout, ht);
				printf(",%s,", k);
				pmm_number_put_field(stdout, s->name);
				printf(",%s", s->unit);
				const double v[] = {s->nominal, s->mean, s->sd, s->q025, s->q975};
				for (int q = 0; q < 5; q++) {
					putchar(',');
					pmm_number_put(stdout, v[q]);
				}
				printf(",%zu", s->n);
				for (int q = 0; q < 5; q++) {
					putchar(',');
					pmm_number_put(stdout, s->length ? v[q] / r->L : NAN);
				}
				putchar('\n');
			} else {
				double f = s->length ? 1.0 / r->L : 1.0;
				const char *u = s->length ? "L" : s->unit;
				const char *fm = o->fmt == PMM_REPORT_MARKDOWN ? "| %g | %s | %s | %s | %.5g | %.5g | %.3g | %.5g | %.5g | %zu |\n"
								  : "%-5g %-13s %-26s %-6s %12.6g %12.6g %10.3g %12.6g %12.6g %7zu\n";
				printf(fm, ht, k, s->name, u, s->nominal * f, s->mean * f, s->sd * f, s->q025 * f,
				       s->q975 * f, s->n);
			}
		}
	}
}

/* The notes of a condition: after the table for people; for CSV on stderr
 * (the CSV stays one table), and as '#' lines too with --comments. */
static void note(const struct opts *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note(const struct opts *o, const char *fmt, ...)
{
	va_list ap;
	if (o->fmt != PMM_REPORT_CSV || o->comments) {
		fputs(o->fmt == PMM_REPORT_MARKDOWN ? "\n" : "# ", stdout);
		va_start(ap, fmt);
		vprintf(fmt, ap);
		va_end(ap);
	}
	if (o->fmt == PMM_REPORT_CSV) {
		fputs("pmm mc: ", stderr);
		va_start(ap, fmt);
		vfprintf(stderr, fmt, ap);
		va_end(ap);
	}
}

static void notes(const struct opts *o, double ht, const pmm_mc_result *r)
{
	char k[64];
	if (r->n_nodraw || r->n_invalid)
		note(o, "h/T %g: %zu draws without coefficients (singular bootstrap resample), %zu with an unusable "
		     "mass matrix\n", ht, r->n_nodraw, r->n_invalid);
	for (size_t m = 0; m < r->nman; m++) {
		const pmm_mc_manoeuvre *M = &r->man[m];
		kind_label(&M->man, k, sizeof k);
		if (M->nominal_status)
			note(o, "h/T %g %s: the NOMINAL run did not complete: %s\n", ht, k, M->nominal_message);
		note(o, "h/T %g %s: %zu of %zu draws completed, %zu diverged, %zu failed%s%s\n", ht, k, M->n_ok,
		     r->ndraws, M->n_diverged, M->n_failed, M->first_problem[0] ? "; first: " : "",
		     M->first_problem);
		if (!M->range_checked)
			note(o, "h/T %g %s: tested range not recorded in the model: not checked\n", ht, k);
		else
			note(o, "h/T %g %s: the nominal run %s the tested range; %zu of %zu completed draws left it%s%s\n",
			     ht, k, M->nominal_nrange ? "LEFT" : "stayed inside", M->n_outside, M->n_ok,
			     M->first_outside[0] ? "; first: " : "", M->first_outside);
		for (size_t q = 0; q < M->nominal_nrange; q++) {
			char buf[320];
			fprintf(stderr, "pmm mc: warning: h/T %g %s, nominal run: %s\n", ht, k,
				pmm_sim_range_describe(&M->nominal_range[q], buf, sizeof buf));
		}
	}
}

static int write_values(FILE *f, double ht, const pmm_mc_result *r)
{
	char k[64];
	for (size_t m = 0; m < r->nman; m++) {
		const pmm_mc_manoeuvre *M = &r->man[m];
		kind_label(&M->man, k, sizeof k);
		for (size_t i = 0; i < r->ndraws; i++)
			for (size_t j = 0; j < M->nmeasure; j++) {
				pmm_number_put(f, ht);
				fprintf(f, ",%s,%zu,", k, i);
				pmm_number_put_field(f, M->stat[j].name);
				fprintf(f, ",%s,", M->stat[j].unit);
				pmm_number_put(f, M->values[i * M->nmeasure + j]);
				fputc('\n', f);
			}
	}
	return ferror(f) ? -1 : 0;
}

static int one_condition(const struct opts *o, const pmm_campaign *c, const pmm_campaign_fit *f, size_t k,
			 FILE *vf, const pmm_unc_result *ur)
{
	pmm_error err = {0};
	pmm_mc_source *src = NULL;
	int st = o->method == PMM_MC_BOOTSTRAP ? pmm_mc_source_bootstrap(c, f, k, &src, &err)
					       : pmm_mc_source_covariance(f, k, &src, &err);
	if (!st && ur && (st = pmm_unc_to_mc_source(ur, k, src, &err)))
		pmm_mc_source_free(src);
	if (st)
		return pmm_cli_report("mc", st, &err);
	pmm_mc_opts mo = o->mc;
	char what[64], srcnote[400];
	snprintf(srcnote, sizeof srcnote, "%s", pmm_mc_source_note(src));
	snprintf(what, sizeof what, "h/T %g", f->cond[k].h_T);
	struct progress p = {now(), 0, what};
	if (!o->quiet && mo.ndraws >= 200) {
		mo.progress = show_progress;
		mo.user = &p;
	}
	mo.keep_values = vf != NULL;
	if (o->speed_kn > 0) {
		const pmm_model *m = pmm_mc_source_model(src, NULL);
		const pmm_condition *cd = pmm_model_condition(m, 0);
		const pmm_quantity *sc = pmm_model_ship(m, PMM_SHIP_SCALE);
		double lam = sc && sc->value > 0 ? sc->value : 1.0;
		for (size_t i = 0; i < mo.nman; i++)
			mo.man[i].speed = o->speed_kn * PMM_SIM_KNOT / (cd->speed.value * sqrt(lam));
	}
	pmm_mc_result *r = NULL;
	st = pmm_mc_run(src, &mo, &r, &err);
	pmm_mc_source_free(src);
	if (st)
		return pmm_cli_report("mc", st, &err);
	rows(o, f->cond[k].h_T, r);
	notes(o, f->cond[k].h_T, r);
	if (srcnote[0])
		note(o, "h/T %g: %s\n", f->cond[k].h_T, srcnote);
	if (vf && write_values(vf, f->cond[k].h_T, r))
		st = -1;
	pmm_mc_result_free(r);
	if (st) {
		fprintf(stderr, "pmm mc: error writing %s\n", o->values);
		return PMM_EXIT_FAIL;
	}
	return 0;
}

static void preamble(const struct opts *o, const pmm_campaign_fit *f)
{
	if (o->fmt == PMM_REPORT_CSV && !o->comments)
		return;
	const char *lead = o->fmt == PMM_REPORT_MARKDOWN ? "- " : "# ";  /* Markdown: a list, one item a line */
	const pmm_condition *c = pmm_model_condition(f->model, 0);
	printf("%spmm %s mc: campaign %s, %s procedure; %s draws: %zu, seed %llu, %d thread%s\n", lead,
	       pmm_version(), o->campaign, pmm_campaign_fit_procedure_name(o->procedure),
	       o->method == PMM_MC_BOOTSTRAP ? "bootstrap (runs resampled within each mode, chosen terms refitted)"
					     : "covariance (multivariate normal per equation, the static stage carried into the dynamic)",
	       o->mc.ndraws, (unsigned long long)o->mc.seed, o->mc.nthreads, o->mc.nthreads > 1 ? "s" : "");
	printf("%sfull scale; rudder rate %g deg/s; rtol %g; eta = (n/n0)(U0/u); m' %.6g, I'z %.6g (%s), x'G %g\n",
	       lead, o->mc.cfg.rudder_rate, o->mc.cfg.rtol, c->mass[PMM_MASS_M].value, c->mass[PMM_MASS_IZ].value,
	       c->mass[PMM_MASS_IZ].source == PMM_SOURCE_ASSUMED ? "assumed" : "given",
	       c->mass[PMM_MASS_XG].value);
	printf("%sstatistics over the draws that completed each manoeuvre; lengths in ship lengths L%s\n", lead,
	       o->fmt == PMM_REPORT_CSV ? " in the [L] columns" : "");
}

/* The combined measurement covariance: pmm uncertainty's linear method. */
static int measurement(const struct opts *o, const pmm_campaign *c, pmm_unc_result **ur)
{
	pmm_error err = {0};
	pmm_unc_spec sp = c->uncertainty;
	int st = o->inputs ? pmm_unc_spec_read(o->inputs, &sp, &err) : PMM_OK;
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.procedure = o->procedure;
	fo.nthreads = o->mc.nthreads;
	pmm_unc_opts uo;
	pmm_unc_opts_default(&uo);
	uo.ndraws = 0;
	uo.nthreads = o->mc.nthreads;
	if (st == PMM_OK)
		st = pmm_uncertainty_run(c, &sp, &fo, &uo, ur, &err);
	return st ? pmm_cli_report("mc", st, &err) : 0;
}

int cmd_mc(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_campaign *c;
	pmm_campaign_fit *f;
	if ((st = pmm_cli_fit_campaign("mc", o.campaign, o.procedure, o.mc.nthreads, &c, &f)))
		return st;
	FILE *vf = NULL;
	if (o.values && !(vf = fopen(o.values, "w"))) {
		fprintf(stderr, "pmm mc: cannot write %s\n", o.values);
		st = PMM_EXIT_USAGE;
	}
	pmm_unc_result *ur = NULL;
	if (!st && o.measurement)
		st = measurement(&o, c, &ur);
	size_t done = 0;
	if (!st) {
		preamble(&o, f);
		if (ur)
			note(&o, "draws from the combined measurement covariance (pmm uncertainty: bias of the stated "
			     "inputs plus precision), not the fit's s^2 (X'X)^-1\n");
		header(&o);
		if (vf)
			fprintf(vf, "h_T,manoeuvre,draw,measure,unit,value\n");
	}
	for (size_t k = 0; !st && k < f->ncond; k++) {
		if (!pmm_cli_sailed_condition(f, k, o.have_depth, o.depth))
			continue;
		st = one_condition(&o, c, f, k, vf, ur);
		done++;
	}
	if (!st && done == 0) {
		fprintf(stderr, "pmm mc: the campaign has no condition at h/T %g\n", o.depth);
		st = PMM_EXIT_USAGE;
	}
	if (vf && fclose(vf) && !st) {
		fprintf(stderr, "pmm mc: error writing %s\n", o.values);
		st = PMM_EXIT_FAIL;
	}
	int wr = pmm_cli_flush_stdout();
	pmm_unc_result_free(ur);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	return st ? st : wr;
}
