/* pmm replay: sails a free-running record's rudder and propeller history
 * with a model condition and sets the predicted histories beside the
 * measured ones: error measures over the whole record and per stretch
 * between rudder orders, the standard measures from both histories, or the
 * two series side by side as CSV (docs/replay.md). */
#include "commands.h"

#include <pmm/model.h>
#include <pmm/replay.h>
#include <pmm/sim.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm replay [OPTIONS] MODEL RECORD\n"
	"Sail the recorded rudder angle and propeller rate of RECORD (a CSV file with\n"
	"a channel map in its comment lines, docs/replay.md) with the condition of\n"
	"MODEL from the recorded initial state, and compare with the measured u, v,\n"
	"r, heading and position.\n"
	"\n"
	"Options:\n"
	"  -d, --depth H_T     model condition (default: the record's '# h/T', else\n"
	"                      the first ahead condition)\n"
	"  -o, --output WHAT   summary (default: errors, segments, measures),\n"
	"                      errors (CSV), measures (CSV), series (CSV: measured and\n"
	"                      predicted side by side at every record time)\n"
	"  -f, --format FMT    summary: text (default) or markdown\n"
	"  -t, --rtol TOL      relative tolerance of the integration (1e-8)\n"
	"      --paper-rigid-body  centripetal term m' r' as eq. (5) prints it\n"
	"  -h, --help          this help\n"
	"\n"
	"Errors are predicted - measured: heading and drift in deg, yaw rate in\n"
	"deg/s, speed U in m/s, position the distance between the tracks in m.\n"
	"Exit status: 0 ok, 1 the simulation diverged or failed, 2 bad usage or input.\n";

enum out { OUT_SUMMARY, OUT_ERRORS, OUT_MEASURES, OUT_SERIES };

struct opts {
	int have_depth, out;
	double depth;
	pmm_report_format fmt;
	pmm_sim_config cfg;
	const char *model, *record;
};

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"depth", required_argument, NULL, 'd'}, {"output", required_argument, NULL, 'o'},
		{"format", required_argument, NULL, 'f'}, {"rtol", required_argument, NULL, 't'},
		{"paper-rigid-body", no_argument, NULL, PMM_CLI_SIM_PAPER}, {"help", no_argument, NULL, 'h'},
		{NULL, 0, NULL, 0}};
	static const char *const outs[] = {"summary", "errors", "measures", "series"};
	*o = (struct opts){.fmt = PMM_REPORT_TEXT};
	pmm_sim_config_default(&o->cfg);
	int ch, st;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "d:o:f:t:h", longopts, NULL)) != -1) {
		switch (ch) {
		case 'd':
			if (pmm_cli_parse_double(optarg, &o->depth) || !(o->depth > 0))
				return pmm_cli_usage_error("replay", "--depth: '%s' is not a number > 0", optarg);
			o->have_depth = 1;
			break;
		case 'o':
			if ((o->out = pmm_cli_choice(optarg, outs, 4)) < 0)
				return pmm_cli_usage_error("replay", "--output '%s': summary, errors, measures or series",
							   optarg);
			break;
		default:
			if ((st = pmm_cli_sail_option("replay", ch, optarg, usage_text, &o->fmt, &o->cfg)))
				return st;
		}
	}
	st = pmm_cli_operands("replay", argc, argv, "MODEL and RECORD", &o->model, &o->record);
	if (st)
		return st;
	if (o->out == OUT_SUMMARY && o->fmt == PMM_REPORT_CSV)
		return pmm_cli_usage_error("replay", "the summary is text or markdown; -o errors, measures or "
					   "series give CSV");
	return 0;
}

static int find_condition(const struct opts *o, const pmm_model *m, double h_T, size_t *cond)
{
	if (pmm_cli_ahead_condition(m, h_T, cond) == 0)
		return 0;
	fprintf(stderr, "pmm replay: %s has no ahead condition at h/T %g\n", o->model, h_T);
	return PMM_EXIT_USAGE;
}

static const char *const qname[PMM_RQ_COUNT] = {"heading", "yaw rate", "speed U", "drift angle", "position"};
static const char *const qunit[PMM_RQ_COUNT] = {"deg", "deg/s", "m/s", "deg", "m"};

static void header(const struct opts *o, const pmm_record *rec, const pmm_sim_ship_info *in, const char *lead)
{
	printf("%spmm %s replay: model %s, condition h/T %g; record %s: %zu samples, %s scale, t %g..%g s\n", lead,
	       pmm_version(), o->model, in->h_T, o->record, rec->n, rec->full_scale ? "full" : "model",
	       rec->ch[PMM_REC_TIME][0], rec->ch[PMM_REC_TIME][rec->n - 1]);
	printf("%sinputs as recorded, linear between samples (no rudder servo); propeller %s; eta = (n/n0)(U0/u); "
	       "rtol %g; errors are predicted - measured\n", lead,
	       rec->ch[PMM_REC_RATE] ? "rate n/n0 as recorded"
				     : "n/n0 = (n/n(0)) (u(0)/U0): the first sample is the approach",
	       o->cfg.rtol);
	pmm_cli_range_note(stdout, lead, in);
}

static void errors_csv(const pmm_replay *r)
{
	printf("scope,t0 [s],t1 [s],quantity,unit,rms,max,mean\n");
	for (size_t s = 0; s <= r->nseg; s++) {
		const pmm_replay_error *e = s == 0 ? r->err : r->seg[s - 1].err;
		char scope[32];
		snprintf(scope, sizeof scope, s == 0 ? "record" : "segment %zu", s);
		double t0 = s == 0 ? r->pred[0].t : r->seg[s - 1].t0, t1 = s == 0 ? r->pred[r->n - 1].t : r->seg[s - 1].t1;
		for (int q = 0; q < PMM_RQ_COUNT; q++) {
			if (isnan(e[q].rms))
				continue;
			printf("%s,%.17g,%.17g,%s,%s,%.17g,%.17g,%.17g\n", scope, t0, t1, qname[q], qunit[q], e[q].rms,
			       e[q].max, e[q].mean);
		}
	}
	if (!isnan(r->pos_end))
		printf("end,%.17g,%.17g,position,m,,%.17g,\n", r->pred[r->n - 1].t, r->pred[r->n - 1].t, r->pos_end);
}

static void measures_csv(const pmm_replay *r)
{
	printf("manoeuvre,measure,unit,measured,predicted,difference,tested range\n");
	for (size_t i = 0; i < r->nmeasure; i++) {
		printf("%s,%s,%s,", r->kind, r->predicted[i].name, r->predicted[i].unit);
		if (!isnan(r->measured[i].value))
			printf("%.17g", r->measured[i].value);
		printf(",%.17g,", r->predicted[i].value);
		if (!isnan(r->measured[i].value))
			printf("%.17g", r->predicted[i].value - r->measured[i].value);
		printf(",%s\n", pmm_cli_range_mark(&r->sim, r->sim.nrange_warn > 0));
	}
}

static void cell(double v)
{
	if (!isnan(v))
		printf("%.17g", v);
}

static void series_csv(const pmm_record *rec, const pmm_replay *r)
{
	static const char *const mk[] = {"u [m/s]", "v [m/s]", "r [deg/s]", "psi [deg]", "x0 [m]", "y0 [m]"};
	static const int ch[] = {PMM_REC_U, PMM_REC_V, PMM_REC_R, PMM_REC_PSI, PMM_REC_X, PMM_REC_Y};
	printf("t [s],delta [deg],eta [-]");
	for (int k = 0; k < 6; k++)
		printf(",measured %s,predicted %s", mk[k], mk[k]);
	printf(",measured U [m/s],predicted U [m/s],measured beta [deg],predicted beta [deg]\n");
	const double deg = 180.0 / M_PI;
	for (size_t i = 0; i < r->n; i++) {
		const pmm_sim_sample *p = &r->pred[i];
		printf("%.17g,%.17g,%.17g", p->t, p->delta * deg, p->eta);
		const double pv[6] = {p->u, p->v, p->r * deg, p->psi * deg, p->x, p->y};
		for (int k = 0; k < 6; k++) {
			double f = (k == 2 || k == 3) ? deg : 1.0;
			printf(",");
			cell(rec->ch[ch[k]] ? rec->ch[ch[k]][i] * f : NAN);
			printf(",%.17g", pv[k]);
		}
		double mu = rec->ch[PMM_REC_U][i], mv = rec->ch[PMM_REC_V] ? rec->ch[PMM_REC_V][i] : NAN;
		printf(",");
		cell(hypot(mu, mv));
		printf(",%.17g,", p->U);
		cell(atan2(-mv, mu) * deg);
		printf(",%.17g\n", p->beta * deg);
	}
}

static void summary(const struct opts *o, const pmm_replay *r)
{
	int md = o->fmt == PMM_REPORT_MARKDOWN;
	printf(md ? "\n| scope | t [s] | quantity | unit | RMS | max | mean |\n|---|---|---|---|---|---|---|\n"
		  : "\n%-12s %-17s %-12s %-5s %11s %11s %11s\n", "scope", "t [s]", "quantity", "unit", "RMS", "max",
	       "mean");
	for (size_t s = 0; s <= r->nseg; s++) {
		const pmm_replay_error *e = s == 0 ? r->err : r->seg[s - 1].err;
		char scope[32], span[48];
		snprintf(scope, sizeof scope, s == 0 ? "record" : "segment %zu", s);
		double t0 = s == 0 ? r->pred[0].t : r->seg[s - 1].t0, t1 = s == 0 ? r->pred[r->n - 1].t : r->seg[s - 1].t1;
		snprintf(span, sizeof span, "%.5g-%.5g", t0, t1);
		for (int q = 0; q < PMM_RQ_COUNT; q++)
			if (!isnan(e[q].rms))
				printf(md ? "| %s | %s | %s | %s | %.4g | %.4g | %.4g |\n" : "%-12s %-17s %-12s %-5s %11.4g %11.4g %11.4g\n",
				       scope, span, qname[q], qunit[q], e[q].rms, e[q].max, e[q].mean);
	}
	if (!isnan(r->pos_end))
		printf(md ? "\nposition error at the end: %.4g m (largest %.4g m)\n" : "\nposition error at the end: %.4g m (largest %.4g m)\n",
		       r->pos_end, r->err[PMM_RQ_POSITION].max);
	if (!r->nmeasure) {
		printf("\nno standard manoeuvre measures (the record does not start from a straight approach, or has "
		       "no turn or zig-zag)\n");
		return;
	}
	printf(md ? "\n| %s | unit | measured | predicted | difference | tested range |\n|---|---|---|---|---|---|\n"
		  : "\n%-22s %-5s %12s %12s %12s  %s\n", r->kind, "unit", "measured", "predicted", "difference", "tested range");
	for (size_t i = 0; i < r->nmeasure; i++) {
		double m = r->measured[i].value, p = r->predicted[i].value;
		printf(md ? "| %s | %s | %.5g | %.5g | %.4g | %s |\n" : "%-22s %-5s %12.5g %12.5g %12.4g  %s\n",
		       r->predicted[i].name, r->predicted[i].unit, m, p, p - m,
		       pmm_cli_range_mark(&r->sim, r->sim.nrange_warn > 0));
	}
}

int cmd_replay(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_model *m = NULL;
	if ((st = pmm_cli_model_read("replay", o.model, &m)))
		return st;
	pmm_record *rec = NULL;
	pmm_error err = {0};
	if ((st = pmm_replay_record_read(o.record, &rec, &err))) {
		pmm_model_free(m);
		return pmm_cli_report("replay", st, &err);
	}
	size_t cond = 0;
	pmm_sim_ship *ship = NULL;
	int code = find_condition(&o, m, o.have_depth ? o.depth : rec->h_T, &cond);
	if (!code && (st = pmm_sim_ship_new(m, cond, &ship, &err)))
		code = pmm_cli_report("replay", st, &err);
	pmm_replay r;
	memset(&r, 0, sizeof r);
	if (!code) {
		pmm_sim_ship_info in;
		pmm_sim_ship_get_info(ship, &in);
		st = pmm_replay_run(ship, &o.cfg, rec, &r);
		const char *lead = o.fmt == PMM_REPORT_MARKDOWN && o.out == OUT_SUMMARY ? "" : "# ";
		header(&o, rec, &in, lead);
		pmm_cli_range_warnings("replay", o.record, &r.sim);
		if (st) {
			fprintf(stderr, "pmm replay: %s: %s\n", o.record, r.sim.message[0] ? r.sim.message : pmm_error_string(st));
			printf("%sINCOMPLETE: %s\n", lead, r.sim.message);
			code = st == PMM_ENOMEM || st == PMM_EINVAL ? PMM_EXIT_USAGE : PMM_EXIT_FAIL;
		}
		if (r.n) {
			if (o.out == OUT_SERIES)
				series_csv(rec, &r);
			else if (o.out == OUT_ERRORS)
				errors_csv(&r);
			else if (o.out == OUT_MEASURES)
				measures_csv(&r);
			else
				summary(&o, &r);
		}
	}
	int wr = pmm_cli_flush_stdout();
	pmm_replay_free(&r);
	pmm_sim_ship_free(ship);
	pmm_replay_record_free(rec);
	pmm_model_free(m);
	return code ? code : wr;
}
