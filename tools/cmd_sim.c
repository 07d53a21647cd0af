/* pmm sim: sails one manoeuvre (or the IMO criteria set, or prints the
 * linear stability figures) with one condition of a model file, and prints
 * its measures (CSV, text or Markdown) or its time history, track, events
 * or spiral points as CSV. Every output opens with the assumptions it rests
 * on: scale, speed, rudder servo, eta definition, mass properties. */
#include "commands.h"

#include <pmm/model.h>
#include <pmm/sim.h>
#include <pmm/report.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm sim [OPTIONS] MODEL MANOEUVRE\n"
	"Simulate a manoeuvre with a model file (docs/model-file.md) in 3 DOF; the\n"
	"equations, conventions and measures are in docs/simulation.md.\n"
	"\n"
	"MANOEUVRE: turn, zigzag, spiral, reverse-spiral, stop, coast, accel, pullout,\n"
	"           straight, imo (the IMO MSC.137(76) criteria table), linear (the\n"
	"           linear derivatives and the stability criterion C)\n"
	"\n"
	"Condition and conditions of the run:\n"
	"  -d, --depth H_T       condition of this h/T (default: the first ahead one)\n"
	"  -V, --speed KN        approach (initial) speed, kn at full scale (default:\n"
	"                        the condition's U0; accel: 0.3 U0)\n"
	"      --speed-ratio X   approach speed as a multiple of U0 instead\n"
	"      --model-scale     run and report at model scale (default full scale,\n"
	"                        Froude scaling with the model file's scale factor)\n"
	"Orders:\n"
	"  -s, --side SIDE       starboard, port or both (default starboard)\n"
	"  -r, --rudder DEG      rudder angle (default 35; zig-zag 20; stop 0)\n"
	"  -p, --psi DEG         zig-zag execute heading change (default 20)\n"
	"      --overshoots N    zig-zag overshoots to sail (default 3)\n"
	"      --heading DEG     turns: heading change at which the run ends (360)\n"
	"      --rate N          propeller rate n/n0 during the manoeuvre (default:\n"
	"                        approach rate; stop: reversed; coast: 0; accel: 1)\n"
	"      --spiral-max X    spiral: largest rudder angle, deg (25); reverse\n"
	"                        spiral: largest r' (0.6)\n"
	"      --spiral-step X   spiral: rudder step, deg (1); reverse: r' step (0.01)\n"
	"      --hold T          straight, pull-out: duration; spiral: longest hold\n"
	"                        per step; in L/U (20, 120, 200; pull-out and spiral\n"
	"                        steps end when the state is steady)\n"
	"Ship and integrator:\n"
	"      --rudder-rate R   rudder servo rate, deg/s at full scale (2.33)\n"
	"      --rudder-max DEG  largest rudder order allowed (35)\n"
	"      --engine-time S   time for an engine order to take effect, s full\n"
	"                        scale (0: at once)\n"
	"      --paper-rigid-body  centripetal term m' r' as eq. (5) prints it,\n"
	"                        instead of the exact m' (u/U) r'\n"
	"  -t, --rtol TOL        relative tolerance of the integration (1e-8)\n"
	"      --stepper S       rk8pd (default), rkf45 or rkck\n"
	"Output:\n"
	"  -o, --output WHAT     measures (default), history, track, events, spiral\n"
	"  -f, --format FMT      measures: csv (default), text or markdown; every CSV\n"
	"                        is one table, header row first (docs/outputs.md):\n"
	"                        history, track, events and spiral have the columns\n"
	"                        side, h_T and L [m] first (both sides in one table)\n"
	"      --comments        CSV: the assumptions as '#' lines above the header\n"
	"                        (pandas comment='#', R comment.char='#')\n"
	"      --dt S            history/track interval, s at the run's scale\n"
	"                        (default L/U / 10); 0 = every integration step\n"
	"  -h, --help            this help\n"
	"\n"
	"Exit status: 0 ok, 1 the simulation diverged or failed (the message says\n"
	"what ran away and when), 2 bad usage or bad input.\n";

enum out { OUT_MEASURES, OUT_HISTORY, OUT_TRACK, OUT_EVENTS, OUT_SPIRAL };

struct opts {
	double depth, speed_kn, speed_ratio, dt;
	pmm_report_format fmt;
	int have_depth, sides, out, have_dt, kind; /* sides: 1, -1 or 0 = both */
	const char *model, *what;
	pmm_sim_config cfg;
	pmm_sim_manoeuvre m;
	int set_rudder, set_spiral_max, set_spiral_step, set_hold;
	double rudder, spiral_max, spiral_step, hold;
	int comments;  /* CSV: the preamble as '#' lines */
	double h_T;    /* the simulated condition's h/T (a column of the series) */
};

static int parse_num(const char *opt, const char *arg, double *v)
{
	return pmm_cli_number("sim", opt, arg, v);
}

static int parse_side(const char *arg, int *side)
{
	if (!strcmp(arg, "starboard") || !strcmp(arg, "stbd"))
		*side = 1;
	else if (!strcmp(arg, "port"))
		*side = -1;
	else if (!strcmp(arg, "both"))
		*side = 0;
	else
		return pmm_cli_usage_error("sim", "side '%s': starboard, port or both", arg);
	return 0;
}

static int parse_choice(const char *arg, const char *const *names, int n, int *out,
			const char *what)
{
	if ((*out = pmm_cli_choice(arg, names, n)) < 0)
		return pmm_cli_usage_error("sim", "unknown %s '%s'", what, arg);
	return 0;
}

enum { O_RATIO = 256, O_OVERSHOOTS, O_HEADING, O_RATE, O_SPMAX, O_SPSTEP, O_HOLD, O_DT, O_COMMENTS };

static const struct option longopts[] = {
	{"depth", required_argument, NULL, 'd'}, {"speed", required_argument, NULL, 'V'},
	{"speed-ratio", required_argument, NULL, O_RATIO},
	{"model-scale", no_argument, NULL, PMM_CLI_SIM_MODEL_SCALE}, {"side", required_argument, NULL, 's'},
	{"rudder", required_argument, NULL, 'r'}, {"psi", required_argument, NULL, 'p'},
	{"overshoots", required_argument, NULL, O_OVERSHOOTS},
	{"heading", required_argument, NULL, O_HEADING}, {"rate", required_argument, NULL, O_RATE},
	{"spiral-max", required_argument, NULL, O_SPMAX},
	{"spiral-step", required_argument, NULL, O_SPSTEP}, {"hold", required_argument, NULL, O_HOLD},
	{"rudder-rate", required_argument, NULL, PMM_CLI_SIM_RUDDER_RATE},
	{"rudder-max", required_argument, NULL, PMM_CLI_SIM_RUDDER_MAX},
	{"engine-time", required_argument, NULL, PMM_CLI_SIM_ENGINE_TIME},
	{"paper-rigid-body", no_argument, NULL, PMM_CLI_SIM_PAPER}, {"rtol", required_argument, NULL, 't'},
	{"stepper", required_argument, NULL, PMM_CLI_SIM_STEPPER}, {"output", required_argument, NULL, 'o'},
	{"format", required_argument, NULL, 'f'}, {"dt", required_argument, NULL, O_DT},
	{"help", no_argument, NULL, 'h'}, {"comments", no_argument, NULL, O_COMMENTS}, {NULL, 0, NULL, 0}};

static int option(struct opts *o, int ch, const char *arg)
{
	static const char *const outs[] = {"measures", "history", "track", "events", "spiral"};
	double v;
	long n;
	switch (ch) {
	case 'd': o->have_depth = 1; return parse_num("--depth", arg, &o->depth);
	case 'V': return parse_num("--speed", arg, &o->speed_kn);
	case O_RATIO: return parse_num("--speed-ratio", arg, &o->speed_ratio);
	case 's': return parse_side(arg, &o->sides);
	case 'r': o->set_rudder = 1; return parse_num("--rudder", arg, &o->rudder);
	case 'p': return parse_num("--psi", arg, &o->m.psi);
	case O_OVERSHOOTS:
		if (pmm_cli_parse_int(arg, 1, 8, &n))
			return pmm_cli_usage_error("sim", "--overshoots: 1 to 8");
		o->m.overshoots = (int)n;
		return 0;
	case O_HEADING: return parse_num("--heading", arg, &o->m.heading_end);
	case O_RATE: return parse_num("--rate", arg, &o->m.rate);
	case O_SPMAX: o->set_spiral_max = 1; return parse_num("--spiral-max", arg, &o->spiral_max);
	case O_SPSTEP: o->set_spiral_step = 1; return parse_num("--spiral-step", arg, &o->spiral_step);
	case O_HOLD: o->set_hold = 1; return parse_num("--hold", arg, &o->hold);
	case 'o': return parse_choice(arg, outs, 5, &o->out, "output");
	case O_COMMENTS: o->comments = 1; return 0;
	case O_DT:
		o->have_dt = 1;
		if (parse_num("--dt", arg, &v))
			return 2;
		o->dt = v;
		return 0;
	default: return pmm_cli_sail_option("sim", ch, arg, usage_text, &o->fmt, &o->cfg);
	}
}

static int parse_args(int argc, char **argv, struct opts *o)
{
	int ch;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "d:V:s:r:p:t:o:f:h", longopts, NULL)) != -1) {
		int st = option(o, ch, optarg);
		if (st)
			return st;
	}
	if (pmm_cli_operands("sim", argc, argv, "MODEL and MANOEUVRE", &o->model, &o->what))
		return PMM_EXIT_USAGE;
	if (!strcmp(o->what, "imo") || !strcmp(o->what, "linear"))
		o->kind = -1;
	else if ((o->kind = pmm_sim_kind_parse(o->what)) < 0)
		return pmm_cli_usage_error("sim", "unknown manoeuvre '%s'", o->what);
	if (o->have_dt && o->dt < 0)
		return pmm_cli_usage_error("sim", "--dt must be >= 0");
	return 0;
}

/* Applies the options to the defaults of the manoeuvre's kind. */
static void finish_manoeuvre(struct opts *o)
{
	pmm_sim_manoeuvre d;
	pmm_sim_manoeuvre_default(&d, o->kind < 0 ? PMM_SIM_TURN : o->kind);
	d.psi = o->m.psi;
	d.overshoots = o->m.overshoots;
	d.heading_end = o->m.heading_end;
	d.rate = o->m.rate;
	if (o->set_rudder)
		d.rudder = o->rudder;
	if (o->set_spiral_max)
		d.spiral_max = o->spiral_max;
	if (o->set_spiral_step)
		d.spiral_step = o->spiral_step;
	if (o->set_hold)
		d.hold = o->hold;
	o->m = d;
}

static int load_ship(const struct opts *o, pmm_model **model, size_t *cond, pmm_sim_ship **ship)
{
	int st = pmm_cli_model_read("sim", o->model, model);
	if (st)
		return st;
	if (pmm_cli_ahead_condition(*model, o->have_depth ? o->depth : NAN, cond)) {
		fprintf(stderr, "pmm sim: %s has no ahead condition%s\n", o->model,
			o->have_depth ? " at that h/T" : "");
		return PMM_EXIT_USAGE;
	}
	pmm_error err = {0};
	st = pmm_sim_ship_new(*model, *cond, ship, &err);
	if (st) {
		snprintf(err.file, sizeof err.file, "%s", o->model);
		return pmm_cli_report("sim", st, &err);
	}
	return 0;
}

static const char *src_name(int s)
{
	static const char *const n[] = {"not said", "measured", "assumed", "fitted", "given"};
	return s >= 0 && s <= 4 ? n[s] : "?";
}

static void preamble(const struct opts *o, const pmm_model *model, size_t cond,
		     const pmm_sim_ship *ship, const char *lead)
{
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(ship, &in);
	const pmm_condition *c = pmm_model_condition(model, cond);
	double lam = o->cfg.full_scale ? in.scale : 1.0;
	double U = o->m.speed * in.U0 * sqrt(lam);
	printf("%spmm %s sim: model %s, condition h/T %g Fn %g (ahead); astern X block: %s\n", lead,
	       pmm_version(), o->model, in.h_T, in.Fn, in.has_astern ? "yes" : "no (ahead X coefficients astern)");
	printf("%s%s scale (lambda = %g%s): L = %.6g m, approach speed %.4g kn (%.4g m/s, %.4g x U0)\n",
	       lead, o->cfg.full_scale ? "full" : "model", in.scale,
	       in.scale_given ? ", Froude scaling" : ", NOT GIVEN in the model: 1 assumed",
	       in.lpp * lam, U / PMM_SIM_KNOT, U, o->m.speed);
	printf("%srudder servo %.4g deg/s at full scale (%.4g deg/s at this scale), orders up to %g deg; "
	       "engine orders take %g s (full scale)\n", lead, o->cfg.rudder_rate,
	       o->cfg.rudder_rate * sqrt(in.scale / lam), o->cfg.rudder_max, o->cfg.engine_time);
	printf("%sprime system with the instantaneous speed U = sqrt(u^2+v^2); eta = (n/n0)(U0/u), "
	       "1 on the approach; centripetal term %s; axes x fwd, y stbd, psi and r positive to starboard\n",
	       lead, o->cfg.paper_rigid_body ? "m' r' (eq. 5 as printed)" : "m' (u/U) r' (exact)");
	printf("%srudder sign: delta %s turns to starboard (from the model's coefficients)\n", lead,
	       in.helm < 0 ? "< 0 (SNAME)" : "> 0");
	static const char *const mn[] = {"m'", "I'z", "x'G"};
	for (int i = 0; i < PMM_MASS_COUNT; i++)
		printf("%s%s = %.6g (%s%s%s)\n", lead, mn[i], c->mass[i].value, src_name(c->mass[i].source),
		       c->mass[i].note ? ": " : "", c->mass[i].note ? c->mass[i].note : "");
	printf("%sintegrator GSL odeiv2 %s, rtol %g\n", lead,
	       o->cfg.stepper == PMM_SIM_RKF45 ? "rkf45" : o->cfg.stepper == PMM_SIM_RKCK ? "rkck" : "rk8pd",
	       o->cfg.rtol);
	pmm_cli_range_note(stdout, lead, &in);
}

static const char *side_name(int s)
{
	return s > 0 ? "starboard" : "port";
}

static void measures_header(pmm_report_format fmt)
{
	if (fmt == PMM_REPORT_CSV)
		printf("manoeuvre,side,rudder [deg],psi [deg],measure,value,unit,value [L],tested range\n");
	else if (fmt == PMM_REPORT_MARKDOWN)
		printf("\n| manoeuvre | side | measure | value | unit | ship lengths | tested range |\n"
		       "|---|---|---|---|---|---|---|\n");
	else
		printf("\n%-15s %-10s %-34s %14s %-9s %10s  %s\n", "manoeuvre", "side", "measure", "value", "unit",
		       "[L]", "tested range");
}

static void measures_rows(const struct opts *o, const pmm_sim_result *r, int side)
{
	const char *k = pmm_sim_kind_name(o->m.kind);
	for (size_t i = 0; i < r->nmeasure; i++) {
		const pmm_sim_measure *m = &r->measure[i];
		double L = m->length ? m->value / r->L : NAN;
		const char *mark = pmm_cli_range_mark(r, m->outside);
		if (o->fmt == PMM_REPORT_CSV) {
			printf("%s,%s,", k, side_name(side));
			pmm_number_put(stdout, o->m.rudder);
			putchar(',');
			pmm_number_put(stdout, o->m.psi);
			putchar(',');
			pmm_number_put_field(stdout, m->name);
			putchar(',');
			pmm_number_put(stdout, m->value);
			putchar(',');
			pmm_number_put_field(stdout, m->unit);
			putchar(',');
			pmm_number_put(stdout, L);
			printf(",%s\n", mark);
		} else if (o->fmt == PMM_REPORT_MARKDOWN) {
			printf("| %s | %s | %s | %.5g | %s | ", k, side_name(side), m->name, m->value, m->unit);
			if (m->length)
				printf("%.4g | %s |\n", L, mark);
			else
				printf(" | %s |\n", mark);
		} else {
			printf("%-15s %-10s %-34s %14.6g %-9s ", k, side_name(side), m->name, m->value, m->unit);
			if (m->length)
				printf("%10.4g  %s\n", L, mark);
			else
				printf("%10s  %s\n", "", mark);
		}
	}
}

static void reals(const double *v, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		if (i)
			putchar(',');
		pmm_number_put(stdout, v[i]);
	}
	putchar('\n');
}

static void sample_row(const pmm_sim_sample *s, double L)
{
	const double v[] = {s->t, s->x, s->y, s->x / L, s->y / L, s->psi * 180 / M_PI, s->u, s->v,
			    s->r * 180 / M_PI, s->delta * 180 / M_PI, s->eta, s->U / PMM_SIM_KNOT,
			    s->beta * 180 / M_PI, s->rp};
	reals(v, sizeof v / sizeof v[0]);
}

/* The leading columns of a series row: side, h_T, L [m]. */
static void keys(const struct opts *o, const pmm_sim_result *r, int side)
{
	printf("%s,", side_name(side));
	pmm_number_put(stdout, o->h_T);
	putchar(',');
	pmm_number_put(stdout, r->L);
	putchar(',');
}

static void series_out(const struct opts *o, const pmm_sim_result *r, int side, int header)
{
	static const char head[] = "t [s],x0 [m],y0 [m],x0 [L],y0 [L],psi [deg],u [m/s],v [m/s],"
				   "r [deg/s],delta [deg],eta [-],U [kn],beta [deg],r' [-]";
	static const char *const evn[] = {"", "order", "execute", "extreme", "heading", "stopped", "steady"};
	/* one table for both sides: the side is a column (and, with --comments,
	 * a '#' line before its rows, as pmm plot reads older files) */
	if (o->comments)
		printf("# side %s%s\n", side_name(side), o->out == OUT_SPIRAL ? "; delta is the model's rudder angle; "
			"branch 0 = from starboard to port" : "");
	const char *keyhead = "side,h_T,L [m],";
	if (o->out == OUT_HISTORY || o->out == OUT_TRACK) {
		if (header)
			printf("%s%s\n", keyhead, head);
		for (size_t i = 0; i < r->nsample; i++) {
			keys(o, r, side);
			sample_row(&r->sample[i], r->L);
		}
	} else if (o->out == OUT_EVENTS) {
		if (header)
			printf("%sevent,%s\n", keyhead, head);
		for (size_t i = 0; i < r->nevent; i++) {
			keys(o, r, side);
			printf("%s,", evn[r->event[i].kind]);
			sample_row(&r->event[i].at, r->L);
		}
	} else {
		if (header)
			printf("%sdelta [deg],r' [-],U [kn],beta [deg],branch,steady,tested range\n", keyhead);
		for (size_t i = 0; i < r->nspiral; i++) {
			const pmm_sim_spiral_point *p = &r->spiral[i];
			const double v[] = {p->delta * 180 / M_PI, p->rp, p->U / PMM_SIM_KNOT, p->beta * 180 / M_PI};
			keys(o, r, side);
			for (int j = 0; j < 4; j++) {
				pmm_number_put(stdout, v[j]);
				putchar(',');
			}
			printf("%d,%d,%s\n", p->branch, p->steady, pmm_cli_range_mark(r, p->outside));
		}
	}
}

static int run_sides(struct opts *o, const pmm_sim_ship *ship, const char *lead)
{
	int sides[2] = {o->sides ? o->sides : 1, -1}, nside = o->sides ? 1 : 2, code = PMM_EXIT_OK;
	if (o->out == OUT_MEASURES)
		measures_header(o->fmt);
	for (int i = 0; i < nside; i++) {
		pmm_sim_result r;
		pmm_sim_result_init(&r);
		o->m.side = sides[i];
		int st = pmm_sim_run(ship, &o->cfg, &o->m, &r);
		if (o->out == OUT_MEASURES)
			measures_rows(o, &r, sides[i]);
		else
			series_out(o, &r, sides[i], i == 0);
		/* a CSV stays one table: its notes go to stderr (with --comments
		 * also as '#' lines) */
		const int csv = o->out != OUT_MEASURES || o->fmt == PMM_REPORT_CSV;
		if (r.message[0] && (!csv || o->comments))
			printf("%s%s %s: %s\n", o->fmt == PMM_REPORT_MARKDOWN && o->out == OUT_MEASURES ? "\n" : "#",
			       st ? " INCOMPLETE" : " note", side_name(sides[i]), r.message);
		char what[64];
		snprintf(what, sizeof what, "%s %s", pmm_sim_kind_name(o->m.kind), side_name(sides[i]));
		pmm_cli_range_warnings("sim", what, &r);
		if (r.message[0] && csv && !st)
			fprintf(stderr, "pmm sim: note: %s: %s\n", side_name(sides[i]), r.message);
		if (st) {
			fprintf(stderr, "pmm sim: %s: %s\n", what, r.message[0] ? r.message : pmm_error_string(st));
			code = st == PMM_ERANGE || st == PMM_EINVAL ? PMM_EXIT_USAGE : PMM_EXIT_FAIL;
		}
		pmm_sim_result_free(&r);
		(void)lead;
	}
	return code;
}

static int imo_table(struct opts *o, const pmm_sim_ship *ship, const char *lead)
{
	pmm_sim_imo_row rows[PMM_SIM_IMO_ROWS];
	size_t n = 0;
	char cond[600] = "";
	int st = pmm_sim_imo(ship, &o->cfg, o->m.speed, rows, &n, cond, sizeof cond);
	if (o->fmt != PMM_REPORT_CSV || o->comments)
		printf("%sIMO MSC.137(76) criteria. %s\n", lead, cond);
	if (o->fmt == PMM_REPORT_CSV)
		printf("criterion,value,limit,unit,verdict,note\n");
	else if (o->fmt == PMM_REPORT_MARKDOWN)
		printf("\n| criterion | value | limit | unit | verdict | note |\n|---|---|---|---|---|---|\n");
	for (size_t i = 0; i < n; i++) {
		const pmm_sim_imo_row *r = &rows[i];
		const char *v = r->pass < 0 ? "not evaluated" : r->pass ? "pass" : "FAIL";
		if (o->fmt == PMM_REPORT_CSV)
		{
			pmm_number_put_field(stdout, r->criterion);
			putchar(',');
			pmm_number_put(stdout, r->value);
			putchar(',');
			pmm_number_put(stdout, r->limit);
			printf(",%s,%s,", r->unit, v);
			pmm_number_put_field(stdout, r->note);
			putchar('\n');
		}
		else if (o->fmt == PMM_REPORT_MARKDOWN)
			printf("| %s | %.4g | %.4g | %s | %s | %s |\n", r->criterion, r->value, r->limit, r->unit, v,
			       r->note);
		else
			printf("%-46s %9.4g <= %-7.4g %-4s %-14s %s\n", r->criterion, r->value, r->limit, r->unit, v,
			       r->note);
	}
	if (st) {
		fprintf(stderr, "pmm sim imo: %s\n", pmm_error_string(st));
		return PMM_EXIT_FAIL;
	}
	return PMM_EXIT_OK;
}

static int linear_out(const struct opts *o, const pmm_sim_ship *ship, const char *lead)
{
	pmm_sim_linear l;
	pmm_sim_linearise(ship, &l);
	const int csv = o->fmt == PMM_REPORT_CSV;
	if (!csv || o->comments)
		printf("%slinear derivatives at eta = 1, v' = r' = delta = 0 (central differences of the model); "
		       "C = Y'v N'r - N'v (Y'r - m'), C > 0: straight running stable\n", lead);
	const char *names[] = {"Y'v", "Y'r", "Y'delta", "N'v", "N'r", "N'delta", "m'", "C", "r'/delta"};
	double v[] = {l.Yv, l.Yr, l.Yd, l.Nv, l.Nr, l.Nd, l.m, l.C, l.r_per_delta};
	if (o->fmt == PMM_REPORT_CSV)
		printf("quantity,value\n");
	else if (o->fmt == PMM_REPORT_MARKDOWN)
		printf("\n| quantity | value |\n|---|---|\n");
	for (int i = 0; i < 9; i++) {
		if (csv) {
			printf("%s,", names[i]);
			pmm_number_put(stdout, v[i]);
			putchar('\n');
		} else {
			printf(o->fmt == PMM_REPORT_MARKDOWN ? "| %s | %.6g |\n" : "%-10s %14.6g\n", names[i], v[i]);
		}
	}
	if (!csv || o->comments)
		printf("%sstraight running is %s (C %s 0)\n", csv ? "# " : "\n",
		       l.C > 0 ? "stable" : "UNSTABLE: the direct spiral has a loop", l.C > 0 ? ">" : "<=");
	return PMM_EXIT_OK;
}

static void set_speed(struct opts *o, const pmm_sim_ship *ship)
{
	pmm_sim_ship_info in;
	pmm_sim_ship_get_info(ship, &in);
	if (o->speed_ratio > 0)
		o->m.speed = o->speed_ratio;
	else if (o->speed_kn > 0)
		o->m.speed = o->speed_kn * PMM_SIM_KNOT / (in.U0 * sqrt(in.scale));
	double lam = o->cfg.full_scale ? in.scale : 1.0;
	if (o->out == OUT_HISTORY || o->out == OUT_TRACK)
		o->cfg.record_dt = o->have_dt ? (o->dt == 0 ? -1.0 : o->dt)
					      : in.lpp * lam / (o->m.speed * in.U0 * sqrt(lam)) / 10.0;
}

int cmd_sim(int argc, char **argv)
{
	struct opts o;
	memset(&o, 0, sizeof o);
	o.fmt = PMM_REPORT_CSV;
	o.sides = 1;
	pmm_sim_config_default(&o.cfg);
	pmm_sim_manoeuvre_default(&o.m, PMM_SIM_TURN);
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	if (o.speed_kn < 0 || o.speed_ratio < 0)
		return pmm_cli_usage_error("sim", "speeds must be > 0");
	finish_manoeuvre(&o);
	pmm_model *model = NULL;
	pmm_sim_ship *ship = NULL;
	size_t cond = 0;
	st = load_ship(&o, &model, &cond, &ship);
	if (st) {
		pmm_model_free(model);
		return st;
	}
	set_speed(&o, ship);
	/* Markdown: the assumptions as a list, one item each (plain lines would
	 * run together into one paragraph) */
	const char *lead = o.fmt == PMM_REPORT_MARKDOWN && o.out == OUT_MEASURES ? "- " : "# ";
	const int csv = o.out != OUT_MEASURES || o.fmt == PMM_REPORT_CSV;
	pmm_sim_ship_info info;
	pmm_sim_ship_get_info(ship, &info);
	o.h_T = info.h_T;
	if (!csv || o.comments)
		preamble(&o, model, cond, ship, lead);
	if (o.kind < 0 && !strcmp(o.what, "imo"))
		st = imo_table(&o, ship, lead);
	else if (o.kind < 0)
		st = linear_out(&o, ship, lead);
	else
		st = run_sides(&o, ship, lead);
	int wr = pmm_cli_flush_stdout();
	pmm_sim_ship_free(ship);
	pmm_model_free(model);
	return st ? st : wr;
}
