/* pmm verify: sails every trial of a trials file (docs/simulation.md) with
 * the model condition of its depth at its approach speed and prints the
 * prediction beside the trial value and their difference, and beside the
 * source's own prediction when it quotes one. A simulation that diverges is
 * reported in its row and on stderr, and the exit status is then 1; bad input
 * in any trial (an unknown measure) prints nothing on stdout and exits 2. */
#include "commands.h"

#include <pmm/model.h>
#include <pmm/sim.h>
#include <pmm/trials.h>
#include <pmm/report.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm verify [OPTIONS] MODEL TRIALS\n"
	"Simulate each trial manoeuvre of TRIALS (a CSV file, docs/simulation.md)\n"
	"with the condition of MODEL at the trial's h/T, at the trial's approach\n"
	"speed, full scale, and print predicted, trial and difference (predicted -\n"
	"trial), and the source's own prediction where the file gives it. A trial\n"
	"is sailed on the side the file states; where its side field is empty (the\n"
	"source does not say) it is sailed on both sides and both rows are printed.\n"
	"\n"
	"Options:\n"
	"  -f, --format FMT   text (default), csv or markdown (csv: one table, header\n"
	"                     row first, docs/outputs.md)\n"
	"      --comments     csv: the assumptions as '#' lines above the header\n"
	"  -t, --rtol TOL     relative tolerance of the integration (1e-8)\n"
	"      --rudder-rate R  rudder servo rate, deg/s full scale (2.33)\n"
	"      --paper-rigid-body  centripetal term m' r' as eq. (5) prints it\n"
	"  -h, --help         this help\n"
	"\n"
	"Exit status: 0 ok, 1 a simulation diverged or failed, 2 bad usage or input\n"
	"(also when the model has no condition at a trial's h/T); on bad input in any\n"
	"trial, such as an unknown measure, nothing is printed on stdout.\n";


struct opts {
	pmm_report_format fmt;
	pmm_sim_config cfg;
	const char *model, *trials;
	int comments;
};

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"format", required_argument, NULL, 'f'}, {"rtol", required_argument, NULL, 't'},
		{"rudder-rate", required_argument, NULL, PMM_CLI_SIM_RUDDER_RATE},
		{"paper-rigid-body", no_argument, NULL, PMM_CLI_SIM_PAPER}, {"help", no_argument, NULL, 'h'},
		{"comments", no_argument, NULL, 'C'},
		{NULL, 0, NULL, 0}};
	*o = (struct opts){.fmt = PMM_REPORT_TEXT};
	pmm_sim_config_default(&o->cfg);
	int ch, st;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "f:t:h", longopts, NULL)) != -1) {
		switch (ch) {
		case 'C':
			o->comments = 1;
			break;
		default:
			if ((st = pmm_cli_sail_option("verify", ch, optarg, usage_text, &o->fmt, &o->cfg)))
				return st;
		}
	}
	return pmm_cli_operands("verify", argc, argv, "MODEL and TRIALS", &o->model, &o->trials);
}

static void header(const struct opts *o, const pmm_model *m)
{
	/* Markdown: a list, or the lines run together into one paragraph */
	const char *lead = o->fmt == PMM_REPORT_MARKDOWN ? "- " : "# ";
	if (o->fmt != PMM_REPORT_CSV || o->comments) {
		printf("%spmm %s verify: model %s, trials %s; full scale, rudder %.4g deg/s, rtol %g, %s\n", lead,
		       pmm_version(), o->model, o->trials, o->cfg.rudder_rate, o->cfg.rtol,
		       o->cfg.paper_rigid_body ? "centripetal m' r' (eq. 5)" : "centripetal m' (u/U) r' (exact)");
		printf("%seta = (n/n0)(U0/u), propeller at the self-propulsion rate of the approach speed; "
		       "difference = predicted - trial\n", lead);
	}
	int ranged = 0;
	for (size_t i = 0; i < pmm_model_condition_count(m); i++)
		ranged |= pmm_model_has_range(pmm_model_condition(m, i));
	const char *range = ranged
		? "checked against the model file's; a prediction taken after its run left it is marked OUTSIDE"
		: "not recorded in the model file: pmm cannot check whether the trials stay inside the data "
		  "the model came from";
	if (o->fmt != PMM_REPORT_CSV || o->comments)
		printf("%stested range: %s\n", lead, range);
	if (o->fmt == PMM_REPORT_CSV)  /* the CSV stays one table: the note on stderr */
		fprintf(stderr, "pmm verify: tested range: %s\n", range);
	if (o->fmt == PMM_REPORT_CSV)
		printf("line,manoeuvre,h/T,speed [kn],side,rudder [deg],psi [deg],measure,unit,predicted,trial,"
		       "difference,paper,paper difference,status\n");
	else if (o->fmt == PMM_REPORT_MARKDOWN)
		printf("\n| manoeuvre | h/T | speed [kn] | side | measure | unit | predicted | trial | difference "
		       "| paper | status |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
	else
		printf("\n%-16s %5s %6s %-9s %-18s %-4s %10s %8s %10s %8s  %s\n", "manoeuvre", "h/T", "kn",
		       "side", "measure", "unit", "predicted", "trial", "difference", "paper", "status");
}

static void cell(pmm_report_format fmt, double v, int width)
{
	if (fmt == PMM_REPORT_CSV) {
		pmm_number_put(stdout, v);
		printf(",");
	} else if (fmt == PMM_REPORT_MARKDOWN) {
		printf(isnan(v) ? "| - " : "| %.4g ", v);
	} else if (isnan(v)) {
		printf(" %*s", width, "-");
	} else {
		printf(" %*.4g", width, v);
	}
}

static void row(const struct opts *o, const pmm_trial *t, int sailed, double pred, const char *status)
{
	char man[80];
	if (t->kind == PMM_SIM_ZIGZAG)
		snprintf(man, sizeof man, "zigzag %g/%g", t->rudder, t->psi);
	else
		snprintf(man, sizeof man, "%s %g", pmm_sim_kind_name(t->kind), t->rudder);
	const char *side = sailed > 0 ? "starboard" : "port"; /* the side sailed */
	double diff = pred - t->trial;
	if (o->fmt == PMM_REPORT_CSV) {
		printf("%ld,%s,", t->line, pmm_sim_kind_name(t->kind));
		cell(o->fmt, t->h_T, 0);
		cell(o->fmt, t->speed_kn, 0);
		printf("%s,", side);
		cell(o->fmt, t->rudder, 0);
		cell(o->fmt, t->psi, 0);
		pmm_number_put_field(stdout, t->measure);
		printf(",%s,", t->unit);
		cell(o->fmt, pred, 0);
		cell(o->fmt, t->trial, 0);
		cell(o->fmt, diff, 0);
		cell(o->fmt, t->paper, 0);
		cell(o->fmt, t->paper - t->trial, 0);
		pmm_number_put_field(stdout, status);
		printf("\n");
		return;
	}
	/* Markdown and text: the same cells, a table's or fixed widths */
	const int md = o->fmt == PMM_REPORT_MARKDOWN;
	const double v[] = {pred, t->trial, diff, t->paper};
	const int width[] = {10, 8, 10, 8};
	printf(md ? "| %s | %g | %g | %s | %s | %s " : "%-16s %5g %6g %-9s %-18s %-4s", man, t->h_T, t->speed_kn, side,
	       t->measure, t->unit);
	for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
		cell(o->fmt, v[k], md ? 0 : width[k]);
	printf(md ? "| %s |\n" : "  %s\n", status);
}

/* What sailing one trial on one side gave, kept until every trial is
 * sailed: bad input in any trial (an unknown measure, a missing condition)
 * must leave stdout empty, so no row is printed before all are known. */
struct outcome {
	const pmm_trial *trial;
	int side;          /* the side sailed: +1 starboard, -1 port */
	double pred;
	char status[300];
	int code;          /* 0 ok, 1 the simulation failed, 2 bad input */
};

/* Sails one trial on side (+1, -1) into out. */
static void one_side(const struct opts *o, const pmm_model *m, const pmm_trial *t, int side,
		     struct outcome *out)
{
	size_t cond;
	out->trial = t;
	out->side = side;
	out->pred = NAN;
	out->status[0] = '\0';
	if (pmm_cli_ahead_condition(m, t->h_T, &cond)) {
		fprintf(stderr, "pmm verify: %s:%ld: the model has no ahead condition at h/T %g\n", o->trials,
			t->line, t->h_T);
		out->code = PMM_EXIT_USAGE;
		return;
	}
	pmm_sim_ship *ship;
	pmm_error err = {0};
	int st = pmm_sim_ship_new(m, cond, &ship, &err);
	if (st) {
		out->code = pmm_cli_report("verify", st, &err);
		return;
	}
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(ship, &in);
	pmm_sim_manoeuvre man;
	pmm_trials_manoeuvre(t, &in, &man);
	man.side = side;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	st = pmm_sim_run(ship, &o->cfg, &man, &r);
	out->pred = pmm_trials_predicted(t, &r);
	int outside = 0;
	for (size_t i = 0; i < r.nmeasure; i++)
		if (!strcmp(r.measure[i].name, t->measure))
			outside = r.measure[i].outside;
	char what[96];
	snprintf(what, sizeof what, "%s:%ld: %s %s", o->trials, t->line, pmm_sim_kind_name(t->kind),
		 side > 0 ? "starboard" : "port");
	pmm_cli_range_warnings("verify", what, &r);
	out->code = PMM_EXIT_OK;
	if (st) {
		snprintf(out->status, sizeof out->status, "FAILED: %.280s",
			 r.message[0] ? r.message : pmm_error_string(st));
		fprintf(stderr, "pmm verify: %s:%ld: %s\n", o->trials, t->line, out->status);
		out->code = st == PMM_ERANGE ? PMM_EXIT_USAGE : PMM_EXIT_FAIL;
	} else if (isnan(out->pred)) {
		snprintf(out->status, sizeof out->status, "no measure '%s' in %s", t->measure, t->unit);
		fprintf(stderr, "pmm verify: %s:%ld: %s; a %s gives:", o->trials, t->line, out->status,
			pmm_sim_kind_name(t->kind));
		for (size_t i = 0; i < r.nmeasure; i++)
			fprintf(stderr, "%s '%s' (%s)", i ? "," : "", r.measure[i].name, r.measure[i].unit);
		fprintf(stderr, "\n");
		out->code = PMM_EXIT_USAGE;
	} else {
		snprintf(out->status, sizeof out->status, "%s%s%s",
			 isnan(t->trial) ? "no trial value: prediction only" : "ok",
			 t->side ? "" : "; side not stated in the file: both sailed",
			 outside ? "; OUTSIDE the tested range (taken after the run left it)" : "");
	}
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(ship);
}

/* Sails one trial on the side its file states, or on both sides (starboard
 * first) when the file does not state one; returns the number of outcomes
 * written to out (1 or 2). */
static size_t one(const struct opts *o, const pmm_model *m, const pmm_trial *t, struct outcome *out)
{
	if (t->side) {
		one_side(o, m, t, t->side, &out[0]);
		return 1;
	}
	one_side(o, m, t, 1, &out[0]);
	if (out[0].code == PMM_EXIT_USAGE)
		return 1;
	one_side(o, m, t, -1, &out[1]);
	return 2;
}

int cmd_verify(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_model *m;
	if ((st = pmm_cli_model_read("verify", o.model, &m)))
		return st;
	pmm_error err = {0};
	pmm_trials *t;
	if ((st = pmm_trials_read(o.trials, &t, &err))) {
		pmm_model_free(m);
		return pmm_cli_report("verify", st, &err);
	}
	struct outcome *res = calloc(t->n ? 2 * t->n : 1, sizeof *res);
	if (!res) {
		pmm_trials_free(t);
		pmm_model_free(m);
		fprintf(stderr, "pmm verify: out of memory\n");
		return PMM_EXIT_FAIL;
	}
	int code = PMM_EXIT_OK;
	size_t nres = 0;
	for (size_t i = 0; i < t->n; i++) {
		size_t k = one(&o, m, &t->row[i], &res[nres]);
		for (size_t j = nres; j < nres + k; j++)
			if (res[j].code > code)
				code = res[j].code;
		nres += k;
	}
	int wr = PMM_EXIT_OK;
	if (code != PMM_EXIT_USAGE) {  /* bad input: nothing on stdout */
		header(&o, m);
		for (size_t i = 0; i < nres; i++)
			row(&o, res[i].trial, res[i].side, res[i].pred, res[i].status);
		wr = pmm_cli_flush_stdout();
	}
	free(res);
	pmm_trials_free(t);
	pmm_model_free(m);
	return code ? code : wr;
}
