/* pmm sensitivity: how much the predicted manoeuvres move with what the PMM
 * tests did not measure: the radius of gyration (I'z), x'G, the rudder rate
 * and the definition of eta. Sweeps each over a list of values (one at a
 * time, the rest as in the model file) for every ahead condition and prints
 * the key measures of the 35 deg turn and the 20/20 and 10/10 zig-zags. */
#include "commands.h"

#include <pmm/model.h>
#include <pmm/sensitivity.h>
#include <pmm/report.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm sensitivity [OPTIONS] MODEL\n"
	"Sensitivity of the 35 deg turn and the 20/20 and 10/10 zig-zags to the values\n"
	"the PMM tests do not give, one at a time (docs/uncertainty.md):\n"
	"\n"
	"      --iz-k LIST       radii of gyration k/L, I'z = m' (k/L)^2\n"
	"                        (default 0.2,0.225,0.25,0.275,0.3)\n"
	"      --xg LIST         x'G, I'z held (default -0.02,-0.01,0.01,0.02)\n"
	"      --rate LIST       rudder rates, deg/s full scale (default 1.5,3.5,5)\n"
	"      --eta LIST        eta definitions: default = rate-speed (n/n0)(U0/u),\n"
	"                        rate (n/n0), rate-total (n/n0)(U0/U) (default rate,rate-total)\n"
	"                        an empty LIST ('') leaves the sweep out\n"
	"  -d, --depth H_T       only this condition (default: every ahead condition)\n"
	"  -V, --speed KN        approach speed, kn at full scale (default: U0)\n"
	"  -f, --format FMT      csv (default: one table, header row first,\n"
	"                        docs/outputs.md), text or markdown\n"
	"      --comments        csv: the assumptions as a '#' line above the header\n"
	"  -q, --quiet           (accepted; nothing is printed on stderr but errors)\n"
	"  -h, --help            this help\n"
	"\n"
	"Exit status: 0 ok (a diverging run is reported in its row), 1 a failed\n"
	"computation, 2 bad usage or bad input.\n";

#define MAXV 32

struct opts {
	const char *model;
	pmm_report_format fmt;
	int have_depth, comments;
	double depth, speed_kn;
	double v[PMM_SENS_PARAMS][MAXV];
	size_t nv[PMM_SENS_PARAMS];
};

static int parse_list(const char *opt, const char *arg, int param, struct opts *o)
{
	o->nv[param] = 0;
	char buf[512];
	snprintf(buf, sizeof buf, "%s", arg);
	for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		if (o->nv[param] == MAXV)
			return pmm_cli_usage_error("sensitivity", "%s: at most %d values", opt, MAXV);
		double v;
		if (param == PMM_SENS_ETA) {
			int d = pmm_sensitivity_eta_parse(t);
			if (d < 0)
				return pmm_cli_usage_error("sensitivity", "--eta: '%s': default, rate-speed, rate or rate-total", t);
			v = d;
		} else if (pmm_cli_parse_double(t, &v)) {
			return pmm_cli_usage_error("sensitivity", "%s: '%s' is not a number", opt, t);
		}
		if ((param == PMM_SENS_GYRATION && !(v > 0 && v < 1)) || (param == PMM_SENS_RUDDER_RATE && !(v > 0)) ||
		    (param == PMM_SENS_XG && !(fabs(v) < 0.5)))
			return pmm_cli_usage_error("sensitivity", "%s: %g out of range", opt, v);
		o->v[param][o->nv[param]++] = v;
	}
	return 0;
}

static void defaults(struct opts *o)
{
	*o = (struct opts){.fmt = PMM_REPORT_CSV};
	static const double k[] = {0.2, 0.225, 0.25, 0.275, 0.3}, x[] = {-0.02, -0.01, 0.01, 0.02},
			    r[] = {1.5, 3.5, 5.0}, e[] = {PMM_ETA_RATE, PMM_ETA_RATE_TOTAL};
	memcpy(o->v[PMM_SENS_GYRATION], k, sizeof k);
	o->nv[PMM_SENS_GYRATION] = 5;
	memcpy(o->v[PMM_SENS_XG], x, sizeof x);
	o->nv[PMM_SENS_XG] = 4;
	memcpy(o->v[PMM_SENS_RUDDER_RATE], r, sizeof r);
	o->nv[PMM_SENS_RUDDER_RATE] = 3;
	memcpy(o->v[PMM_SENS_ETA], e, sizeof e);
	o->nv[PMM_SENS_ETA] = 2;
}

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option lo[] = {
		{"iz-k", required_argument, NULL, 'k'}, {"xg", required_argument, NULL, 'x'},
		{"rate", required_argument, NULL, 'r'}, {"eta", required_argument, NULL, 'e'},
		{"depth", required_argument, NULL, 'd'}, {"speed", required_argument, NULL, 'V'},
		{"format", required_argument, NULL, 'f'}, {"quiet", no_argument, NULL, 'q'},
		{"help", no_argument, NULL, 'h'}, {"comments", no_argument, NULL, 'C'}, {NULL, 0, NULL, 0}};
	defaults(o);
	int ch, st = 0;
	optind = 1;
	while (!st && (ch = getopt_long(argc, argv, "d:V:f:qh", lo, NULL)) != -1) {
		switch (ch) {
		case 'k': st = parse_list("--iz-k", optarg, PMM_SENS_GYRATION, o); break;
		case 'x': st = parse_list("--xg", optarg, PMM_SENS_XG, o); break;
		case 'r': st = parse_list("--rate", optarg, PMM_SENS_RUDDER_RATE, o); break;
		case 'e': st = parse_list("--eta", optarg, PMM_SENS_ETA, o); break;
		case 'd':
			o->have_depth = 1;
			if (pmm_cli_parse_double(optarg, &o->depth))
				st = pmm_cli_usage_error("sensitivity", "--depth: '%s' is not a number", optarg);
			break;
		case 'V':
			if (pmm_cli_parse_double(optarg, &o->speed_kn) || !(o->speed_kn > 0))
				st = pmm_cli_usage_error("sensitivity", "--speed: a speed > 0 in kn");
			break;
		case 'f':
			st = pmm_cli_parse_format("sensitivity", optarg, PMM_CLI_FORMATS_TABLE, &o->fmt);
			break;
		case 'q': break;
		case 'C': o->comments = 1; break;
		default: return pmm_cli_other_option("sensitivity", ch, usage_text);
		}
	}
	return st ? st : pmm_cli_operands("sensitivity", argc, argv, "one MODEL", &o->model, NULL);
}

/* The columns: manoeuvre index, measure, length (in L). */
static const struct col {
	int man;
	const char *measure, *label, *brief;
	int length;
} cols[] = {
	{0, "advance", "advance [L]", "adv [L]", 1},
	{0, "tactical diameter", "tactical diameter [L]", "TD [L]", 1},
	{0, "steady turning diameter", "diameter at end (steady or not) [L]", "D [L]", 1},
	{1, "overshoot 1", "20/20 overshoot 1 [deg]", "20/20 os1", 0},
	{1, "overshoot 2", "20/20 overshoot 2 [deg]", "20/20 os2", 0},
	{2, "overshoot 1", "10/10 overshoot 1 [deg]", "10/10 os1", 0},
	{2, "overshoot 2", "10/10 overshoot 2 [deg]", "10/10 os2", 0},
};
#define NCOL (sizeof cols / sizeof cols[0])

static void value_text(const pmm_sensitivity_point *p, char *buf, size_t size)
{
	if (p->param == PMM_SENS_BASE)
		snprintf(buf, size, "as in the model");
	else if (p->param == PMM_SENS_ETA)
		snprintf(buf, size, "%s", pmm_sensitivity_eta_text((int)p->value));
	else
		snprintf(buf, size, "%g", p->value);
}

static void header(const struct opts *o)
{
	if (o->fmt == PMM_REPORT_CSV) {
		printf("h/T,parameter,value,I'z,x'G");
		for (size_t c = 0; c < NCOL; c++)
			printf(",%s", cols[c].label);
		printf(",note\n");
	} else if (o->fmt == PMM_REPORT_MARKDOWN) {
		printf("\n| h/T | parameter | value | I'z | x'G |");
		for (size_t c = 0; c < NCOL; c++)
			printf(" %s |", cols[c].label);
		printf("\n|---|---|---|---|---|");
		for (size_t c = 0; c < NCOL; c++)
			printf("---|");
		printf("\n");
	} else {
		printf("\n%-5s %-22s %-15s %10s %7s", "h/T", "parameter", "value", "I'z", "x'G");
		for (size_t c = 0; c < NCOL; c++)
			printf(" %9s", cols[c].brief);
		printf("\n");
	}
}

static void point_row(const struct opts *o, double ht, const pmm_sensitivity_point *p)
{
	char v[40], note[400] = "";
	value_text(p, v, sizeof v);
	for (int k = 0; k < 3; k++)
		if (p->status[k]) {
			size_t len = strlen(note);
			snprintf(note + len, sizeof note - len, "%s%s: %s", len ? "; " : "", k == 0 ? "turn" : k == 1 ? "20/20" : "10/10",
				 p->message[k]);
		}
	const char *pn = pmm_sensitivity_param_name(p->param);
	if (o->fmt == PMM_REPORT_CSV) {
		pmm_number_put(stdout, ht);
		printf(",%s,", pn);
		pmm_number_put_field(stdout, v);
		putchar(',');
		pmm_number_put(stdout, p->Iz);
		putchar(',');
		pmm_number_put(stdout, p->xG);
	}
	else if (o->fmt == PMM_REPORT_MARKDOWN)
		printf("| %g | %s | %s | %.6g | %g |", ht, pn, v, p->Iz, p->xG);
	else
		printf("%-5g %-22s %-15s %10.4g %7g", ht, pn, v, p->Iz, p->xG);
	for (size_t c = 0; c < NCOL; c++) {
		double x = pmm_sensitivity_get(p, (size_t)cols[c].man, cols[c].measure);
		if (isnan(x) && !strcmp(cols[c].measure, "steady turning diameter")) /* a turn not yet steady */
			x = pmm_sensitivity_get(p, (size_t)cols[c].man, "turning diameter at end");
		if (cols[c].length && p->L > 0)
			x /= p->L;
		if (o->fmt == PMM_REPORT_CSV) {
			putchar(',');
			pmm_number_put(stdout, isfinite(x) ? x : NAN);
		}
		else if (o->fmt == PMM_REPORT_MARKDOWN)
			isfinite(x) ? printf(" %.4g |", x) : printf(" - |");
		else
			isfinite(x) ? printf(" %9.4f", x) : printf(" %9s", "-");
	}
	if (o->fmt == PMM_REPORT_CSV) {
		putchar(',');
		pmm_number_put_field(stdout, note);
		putchar('\n');
	}
	else if (o->fmt == PMM_REPORT_MARKDOWN)
		printf("%s\n", note[0] ? "" : "");
	else
		printf("%s%s\n", note[0] ? "  " : "", note);
}

static int one_condition(const struct opts *o, const pmm_model *m, size_t ci)
{
	const pmm_condition *c = pmm_model_condition(m, ci);
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	pmm_sim_manoeuvre man[3];
	pmm_sim_manoeuvre_default(&man[0], PMM_SIM_TURN);
	pmm_sim_manoeuvre_default(&man[1], PMM_SIM_ZIGZAG);
	pmm_sim_manoeuvre_default(&man[2], PMM_SIM_ZIGZAG);
	man[2].rudder = man[2].psi = 10;
	if (o->speed_kn > 0) {
		const pmm_quantity *sc = pmm_model_ship(m, PMM_SHIP_SCALE);
		double lam = sc && sc->value > 0 ? sc->value : 1.0;
		for (int k = 0; k < 3; k++)
			man[k].speed = o->speed_kn * PMM_SIM_KNOT / (c->speed.value * sqrt(lam));
	}
	pmm_sensitivity_sweep sw[PMM_SENS_PARAMS];
	size_t nsw = 0;
	for (int p = 0; p < PMM_SENS_PARAMS; p++)
		if (o->nv[p])
			sw[nsw++] = (pmm_sensitivity_sweep){p, o->nv[p], o->v[p]};
	pmm_sensitivity_point *pt = NULL;
	size_t n = 0;
	pmm_error err = {0};
	int st = pmm_sensitivity_run(m, ci, &cfg, man, 3, sw, nsw, &pt, &n, &err);
	if (st)
		return pmm_cli_report("sensitivity", st, &err);
	for (size_t i = 0; i < n; i++)
		point_row(o, c->h_T, &pt[i]);
	free(pt);
	return 0;
}

int cmd_sensitivity(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_model *m;
	if ((st = pmm_cli_model_read("sensitivity", o.model, &m)))
		return st;
	const char *lead = o.fmt == PMM_REPORT_MARKDOWN ? "" : "# ";
	if (o.fmt != PMM_REPORT_CSV || o.comments)
		printf("%spmm %s sensitivity: model %s; full scale, rudder rate 2.33 deg/s, eta = (n/n0)(U0/u) and the "
	       "model's I'z, x'G unless the row changes them; one parameter at a time; x'G rows hold I'z\n",
	       lead, pmm_version(), o.model);
	header(&o);
	size_t done = 0;
	for (size_t i = 0; !st && i < pmm_model_condition_count(m); i++) {
		const pmm_condition *c = pmm_model_condition(m, i);
		if (c->regime != PMM_REGIME_AHEAD || (o.have_depth && fabs(c->h_T - o.depth) > 1e-9))
			continue;
		st = one_condition(&o, m, i);
		done++;
	}
	if (!st && !done) {
		fprintf(stderr, "pmm sensitivity: %s has no ahead condition%s\n", o.model, o.have_depth ? " at that h/T" : "");
		st = PMM_EXIT_USAGE;
	}
	int wr = pmm_cli_flush_stdout();
	pmm_model_free(m);
	return st ? st : wr;
}
