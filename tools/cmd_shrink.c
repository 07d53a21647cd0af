/* pmm remedies: remedies for collinearity beyond stepwise selection. Fits a
 * campaign (as pmm fit --all), refits every stage of every equation on all
 * its candidate terms by least squares, ridge (penalty by GCV) and
 * truncated SVD (directions by GCV), prints each stage in the Table-2
 * layout beside the selected model, and sails the 35 deg turn and the
 * 20/20 zig-zag with the model of each method. */
#include "commands.h"

#include <pmm/parallel.h>

#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/shrink.h>
#include <pmm/sim.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm remedies [OPTIONS] CAMPAIGN\n"
	"Remedies for collinearity: every stage of the campaign fit refitted on all its\n"
	"candidate terms by OLS, ridge regression (penalty by generalised cross-\n"
	"validation) and truncated SVD (GCV), in the Table-2 layout with effective\n"
	"degrees of freedom, and the manoeuvres each model predicts beside the\n"
	"selected model's (docs/uncertainty.md).\n"
	"\n"
	"  -d, --depth H_T       only this condition (default: every ahead condition)\n"
	"      --procedure P     sequential (default) or joint (as pmm fit --all)\n"
	"  -f, --format FMT      text (default), markdown or csv; csv is one tidy table\n"
	"                        of the coefficients (h_T, Fn, equation, stage, method,\n"
	"                        term, estimate, t_value, df, lambda, k, STD, R, GCV;\n"
	"                        docs/outputs.md), without the manoeuvres\n"
	"      --manoeuvres-csv FILE  also write the manoeuvres of each model to FILE\n"
	"                        (CSV: h_T, manoeuvre, measure, unit, one column per model)\n"
	"      --no-manoeuvres   only the reports\n"
	"  -h, --help            this help\n"
	"\n"
	"Exit status: 0 ok, 1 a failed computation, 2 bad usage or bad input.\n";

struct opts {
	const char *campaign;
	int procedure, have_depth, no_man;
	const char *man_csv;  /* --manoeuvres-csv */
	FILE *man;            /* where the manoeuvre table goes: stdout, man_csv or NULL */
	int man_started;      /* its CSV header is written */
	double depth;
	pmm_report_opts ro;
};

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option lo[] = {
		{"depth", required_argument, NULL, 'd'}, {"procedure", required_argument, NULL, 'P'},
		{"format", required_argument, NULL, 'f'}, {"no-manoeuvres", no_argument, NULL, 'N'},
		{"manoeuvres-csv", required_argument, NULL, 'M'},
		{"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
	memset(o, 0, sizeof *o);
	pmm_report_default(&o->ro);
	int ch;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "d:f:h", lo, NULL)) != -1) {
		switch (ch) {
		case 'd':
			o->have_depth = 1;
			if (pmm_cli_parse_double(optarg, &o->depth))
				return pmm_cli_usage_error("remedies", "--depth: '%s' is not a number", optarg);
			break;
		case 'P':
			if (pmm_cli_parse_procedure("remedies", optarg, &o->procedure))
				return PMM_EXIT_USAGE;
			break;
		case 'f': {
			if (pmm_cli_parse_format("remedies", optarg, PMM_CLI_FORMATS_TABLE, &o->ro.format))
				return PMM_EXIT_USAGE;
			break;
		}
		case 'N': o->no_man = 1; break;
		case 'M': o->man_csv = optarg; break;
		default: return pmm_cli_other_option("remedies", ch, usage_text);
		}
	}
	return pmm_cli_operands("remedies", argc, argv, "one CAMPAIGN", &o->campaign, NULL);
}

/* The measures of one manoeuvre for the selected model and each method. */
#define NMODEL (1 + PMM_SHRINK_METHODS)

static void sail(const pmm_model *const model[NMODEL], const size_t cond[NMODEL], int kind,
		 pmm_sim_result res[NMODEL])
{
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	pmm_sim_manoeuvre m;
	pmm_sim_manoeuvre_default(&m, kind);
	for (int i = 0; i < NMODEL; i++) {
		pmm_sim_result_init(&res[i]);
		pmm_sim_ship *s = NULL;
		pmm_error err = {0};
		if (!model[i])
			snprintf(res[i].message, sizeof res[i].message, "no model (a fit failed)");
		else if (pmm_sim_ship_new(model[i], cond[i], &s, &err))
			snprintf(res[i].message, sizeof res[i].message, "%.200s", err.text);
		else
			pmm_sim_run(s, &cfg, &m, &res[i]);
		pmm_sim_ship_free(s);
	}
}

static void manoeuvres(struct opts *o, const pmm_shrink_condition *s, const pmm_model *sel,
		       size_t sel_cond)
{
	FILE *out = o->man;
	static const char *const names[NMODEL] = {"selected", "OLS all terms", "ridge", "tsvd"};
	static const char *const keep[] = {"advance", "transfer", "tactical diameter", "steady turning diameter",
					   "overshoot 1", "overshoot 2", "time to second execute"};
	const pmm_model *model[NMODEL] = {sel, s->model[0], s->model[1], s->model[2]};
	const size_t cond[NMODEL] = {sel_cond, 0, 0, 0};
	pmm_report_format fmt = out != stdout ? PMM_REPORT_CSV : o->ro.format;
	if (fmt != PMM_REPORT_CSV)
		printf("h/T %g: manoeuvres of each model (full scale, defaults of pmm sim); lengths in L\n", s->h_T);
	if (fmt == PMM_REPORT_CSV && !o->man_started)
		fprintf(out, "h_T,manoeuvre,measure,unit,selected,OLS all terms,ridge,tsvd\n");
	o->man_started = 1;
	if (fmt == PMM_REPORT_CSV)
		;
	else if (fmt == PMM_REPORT_MARKDOWN)
		printf("\n| manoeuvre | measure | unit | selected | OLS all terms | ridge | tsvd |\n|---|---|---|---|---|---|---|\n");
	else
		printf("%-12s %-26s %-5s %12s %14s %12s %12s\n", "manoeuvre", "measure", "unit", names[0], names[1],
		       names[2], names[3]);
	int kinds[2] = {PMM_SIM_TURN, PMM_SIM_ZIGZAG};
	for (int k = 0; k < 2; k++) {
		pmm_sim_result res[NMODEL];
		sail(model, cond, kinds[k], res);
		for (size_t q = 0; q < sizeof keep / sizeof keep[0]; q++) {
			double v[NMODEL];
			int any = 0, length = q < 4;
			for (int i = 0; i < NMODEL; i++) {
				v[i] = res[i].status ? NAN : pmm_sim_result_get(&res[i], keep[q]);
				if (length && res[i].L > 0)
					v[i] /= res[i].L;
				any |= isfinite(v[i]);
			}
			if (!any)
				continue;
			const char *kn = kinds[k] == PMM_SIM_TURN ? "turn 35" : "zigzag 20/20";
			const char *u = length ? "L" : q < 6 ? "deg" : "s";
			if (fmt == PMM_REPORT_CSV) {
				pmm_number_put(out, s->h_T);
				fprintf(out, ",%s,%s,%s", kn, keep[q], u);
				for (int i = 0; i < NMODEL; i++) {
					fputc(',', out);
					pmm_number_put(out, isfinite(v[i]) ? v[i] : NAN);
				}
				fputc('\n', out);
			} else
				printf(fmt == PMM_REPORT_MARKDOWN ? "| %s | %s | %s | %.4g | %.4g | %.4g | %.4g |\n"
								  : "%-12s %-26s %-5s %12.4f %14.4f %12.4f %12.4f\n",
				       kn, keep[q], u, v[0], v[1], v[2], v[3]);
		}
		for (int i = 0; i < NMODEL; i++) {
			if (res[i].status || !model[i])
				fprintf(fmt == PMM_REPORT_CSV ? stderr : stdout, "%s%s model, %s: did not complete: %s\n",
					fmt == PMM_REPORT_CSV ? "pmm remedies: " : "  ", names[i], pmm_sim_kind_name(kinds[k]),
					res[i].message);
			pmm_sim_result_free(&res[i]);
		}
	}
	if (fmt != PMM_REPORT_CSV)
		printf("\n");
}

static int one_condition(struct opts *o, const pmm_campaign *c, const pmm_campaign_fit *f, size_t k)
{
	pmm_error err = {0};
	pmm_shrink_condition *s = NULL;
	int st = pmm_shrink_condition_run(c, f, k, &s, &err);
	if (st)
		return pmm_cli_report("remedies", st, &err);
	char title[80];
	snprintf(title, sizeof title, "h/T %g, Fn %.4f", s->h_T, s->Fn);
	pmm_report_opts ro = o->ro;
	ro.title = title;
	char kv[80], h[PMM_REAL_TEXT_MAX], fn[PMM_REAL_TEXT_MAX];
	snprintf(kv, sizeof kv, "%s,%s", pmm_number_text(h, sizeof h, s->h_T), pmm_number_text(fn, sizeof fn, s->Fn));
	ro.key_names = "h_T,Fn";
	ro.key_values = kv;
	for (size_t i = 0; i < s->nstage; i++) {
		if (pmm_shrink_report(stdout, &s->stage[i], &ro))
			st = PMM_EIO;
		if (ro.format == PMM_REPORT_CSV)
			o->ro.no_header = ro.no_header = 1;
	}
	if (o->man)
		manoeuvres(o, s, f->model, f->cond[k].model_index);
	pmm_shrink_condition_free(s);
	return st ? PMM_EXIT_FAIL : 0;
}

int cmd_remedies(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_campaign *c;
	pmm_campaign_fit *f;
	if ((st = pmm_cli_fit_campaign("remedies", o.campaign, o.procedure, pmm_parallel_cores(), &c, &f)))
		return st;
	if (o.ro.format != PMM_REPORT_CSV)
		printf("pmm %s remedies: campaign %s, %s procedure; ridge penalty on unit-length columns, chosen by "
		       "GCV = n RSS/(n - df)^2; TSVD directions by GCV\n", pmm_version(), o.campaign,
		       pmm_campaign_fit_procedure_name(o.procedure));
	/* the manoeuvres: after each condition's reports for people; a CSV
	 * stream holds one table, so with -f csv only into --manoeuvres-csv */
	o.man = o.no_man ? NULL : o.man_csv ? fopen(o.man_csv, "w") : o.ro.format == PMM_REPORT_CSV ? NULL : stdout;
	if (o.man_csv && !o.no_man && !o.man) {
		fprintf(stderr, "pmm remedies: --manoeuvres-csv %s: cannot write\n", o.man_csv);
		st = PMM_EXIT_USAGE;
	}
	size_t done = 0;
	for (size_t k = 0; !st && k < f->ncond; k++) {
		if (!pmm_cli_sailed_condition(f, k, o.have_depth, o.depth))
			continue;
		st = one_condition(&o, c, f, k);
		done++;
	}
	if (!st && done == 0) {
		fprintf(stderr, "pmm remedies: the campaign has no condition at h/T %g\n", o.depth);
		st = PMM_EXIT_USAGE;
	}
	if (o.man && o.man != stdout && fclose(o.man) != 0 && !st) {
		fprintf(stderr, "pmm remedies: --manoeuvres-csv %s: the write failed\n", o.man_csv);
		st = PMM_EXIT_FAIL;
	}
	int wr = pmm_cli_flush_stdout();
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	return st ? st : wr;
}
