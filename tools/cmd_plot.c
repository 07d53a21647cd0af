/* pmm plot: figures from the CSV outputs of the other commands, so that a
 * user can plot their own campaign and their own simulations: `pmm plot fit`
 * (the paper's Figs. 3-12: test points of `pmm harmonics`, the model's
 * curves, residuals) and `pmm plot manoeuvre` (Figs. 13-19: tracks, time
 * histories, zig-zags, spirals of `pmm sim`, trial values overlaid). SVG by
 * default; PDF and PNG when PLplot has a driver for them (`pmm plot
 * devices` says which). */
#include "commands.h"

#include <pmm/model.h>
#include <pmm/plot.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm plot fit KIND [OPTIONS] HARMONICS_CSV\n"
	"       pmm plot manoeuvre KIND [OPTIONS] SIM_CSV...\n"
	"       pmm plot sensitivity [OPTIONS] SENSITIVITY_CSV\n"
	"       pmm plot replay [OPTIONS] SERIES_CSV\n"
	"       pmm plot rows [OPTIONS] ROWS_CSV\n"
	"       pmm plot devices\n"
	"Draw figures (PLplot) from the CSV outputs of pmm harmonics and pmm sim.\n"
	"The format follows the output name: .svg (default), .pdf or .png, when an\n"
	"installed PLplot driver writes it (`pmm plot devices` lists them).\n"
	"\n"
	"pmm plot fit KIND: test points of a `pmm harmonics` CSV per depth, with the\n"
	"model's curves and, below each panel, the residuals (test - model):\n"
	"  drift    mode A: X', Y', N' against the drift angle beta; drift-and-rudder\n"
	"           runs (G) as a family of curves per rudder angle\n"
	"  rudder   mode B: X', Y', N' against the rudder angle delta; G runs as a\n"
	"           family per drift angle\n"
	"  sway     mode C: Y', N' out-of-phase against v'a, in-phase against v.'a\n"
	"  yaw      mode D: Y', N' out-of-phase against r'a, in-phase against r.'a\n"
	"  surge    mode F: X' out-of-phase against u'a, in-phase against u.'a\n"
	"  arm      mode H: X', Y', N' against the rotating arm's r' = r L/U, a\n"
	"           family per drift and rudder angle\n"
	"  -m, --model FILE      model file (docs/model-file.md) for the curves and\n"
	"                        residuals; without it, the test points only\n"
	"  -e, --equation EQ     X, Y or N (repeatable; default: those of the kind)\n"
	"      --eta E           drift, rudder: runs at propulsion ratio E (default 1);\n"
	"                        'all': every eta, a series per depth and eta\n"
	"      --beta B          sway, yaw, surge: runs at drift angle B deg (default\n"
	"                        0); 'all': a series per depth and drift angle\n"
	"      --no-residuals    no residual panels\n"
	"      --include-flagged also runs whose quality flags are not 'ok'\n"
	"\n"
	"pmm plot manoeuvre KIND: one series per file (and per side in a file of\n"
	"`pmm sim --side both`), labelled with the file's condition:\n"
	"  track    turning trajectory x0 against y0 (`pmm sim ... -o history`)\n"
	"  history  speed, yaw rate, heading and drift angle against time\n"
	"  zigzag   heading and rudder angle against time\n"
	"  spiral   steady r' against rudder angle (`pmm sim ... spiral -o spiral`)\n"
	"      --unit U          track axes in m, km or L (ship lengths; default L)\n"
	"      --trials FILE     overlay the trial values of FILE (pmm/trials.h,\n"
	"                        docs/simulation.md) that match the files' conditions\n"
	"\n"
	"pmm plot sensitivity: the tactical diameter and the 20/20 first overshoot\n"
	"against the radius of gyration, x'G and the rudder rate, a series per depth,\n"
	"from `pmm sensitivity -f csv`.\n"
	"\n"
	"pmm plot replay: the measured and predicted tracks and the time histories of\n"
	"heading, yaw rate, speed, drift angle and rudder, from `pmm replay -o series`.\n"
	"pmm plot rows: the residuals of a fit against its fitted values, and the\n"
	"studentized residuals against the leverage, one series per kind of row,\n"
	"from `pmm fit --write-rows FILE` (docs/outputs.md).\n"
	"\n"
	"Common options:\n"
	"  -o, --output FILE     the figure (default plot-KIND.svg)\n"
	"      --title TEXT      the figure's title instead of the built one\n"
	"      --size WxH        size in points (SVG, PDF) or pixels (PNG), default\n"
	"                        1000x750\n"
	"  -v, --verbose         also print what PLplot and its drivers said\n"
	"  -h, --help            this help\n"
	"\n"
	"Exit status: 0 ok, 1 the plot could not be drawn, 2 bad usage or bad input.\n";

struct common {
	const char *output, *title;
	int width, height, verbose;
	char default_output[64];
};

enum { O_ETA = 256, O_BETA, O_NORES, O_FLAGGED, O_TITLE, O_SIZE, O_UNIT, O_TRIALS };

static const struct option longopts[] = {
	{"model", required_argument, NULL, 'm'},   {"equation", required_argument, NULL, 'e'},
	{"eta", required_argument, NULL, O_ETA},    {"beta", required_argument, NULL, O_BETA},
	{"no-residuals", no_argument, NULL, O_NORES},
	{"include-flagged", no_argument, NULL, O_FLAGGED},
	{"unit", required_argument, NULL, O_UNIT},  {"trials", required_argument, NULL, O_TRIALS},
	{"output", required_argument, NULL, 'o'},  {"title", required_argument, NULL, O_TITLE},
	{"size", required_argument, NULL, O_SIZE},  {"verbose", no_argument, NULL, 'v'},
	{"help", no_argument, NULL, 'h'},           {NULL, 0, NULL, 0}};

static int parse_size(const char *arg, struct common *c)
{
	char w[16], *x = strchr(arg, 'x');
	long wv, hv;
	if (!x || (size_t)(x - arg) >= sizeof w)
		return -1;
	memcpy(w, arg, (size_t)(x - arg));
	w[x - arg] = '\0';
	if (pmm_cli_parse_int(w, 64, 8000, &wv) || pmm_cli_parse_int(x + 1, 64, 8000, &hv))
		return -1;
	c->width = (int)wv;
	c->height = (int)hv;
	return 0;
}

/* "all" or a number. */
static int parse_all_or_number(const char *arg, double *v)
{
	if (!strcmp(arg, "all")) {
		*v = NAN;
		return 0;
	}
	return pmm_cli_parse_double(arg, v);
}

static int common_option(struct common *c, int ch, const char *arg)
{
	switch (ch) {
	case 'o': c->output = arg; return 0;
	case O_TITLE: c->title = arg; return 0;
	case 'v': c->verbose = 1; return 0;
	case O_SIZE:
		if (parse_size(arg, c))
			return pmm_cli_usage_error("plot", "--size: expected WxH (64..8000 each), found '%s'", arg);
		return 0;
	default: return pmm_cli_usage_error("plot", "bad option");
	}
}

/* Writes the figure and reports; returns the exit code. */
static int write_figure(pmm_plot *p, const struct common *c)
{
	const char *out = c->output ? c->output : c->default_output;
	pmm_error err = {0};
	pmm_error_clear(&err);
	int st = PMM_OK;
	if (c->title)
		st = pmm_plot_set_title(p, c->title);
	if (st == PMM_OK && c->width)
		st = pmm_plot_set_size(p, c->width, c->height);
	if (st == PMM_OK)
		st = pmm_plot_write(p, out, &err);
	if (c->verbose && *pmm_plot_messages(p))
		fprintf(stderr, "pmm plot: PLplot said:\n%s\n", pmm_plot_messages(p));
	if (st != PMM_OK)
		return pmm_cli_report("plot", st, &err);
	return PMM_EXIT_OK;
}

static int check_output_name(const struct common *c)
{
	const char *out = c->output ? c->output : c->default_output;
	if (pmm_plot_format_of_path(out) < 0)
		return pmm_cli_usage_error("plot", "output '%s': the name must end in .svg, .pdf or .png", out);
	return 0;
}

/* ---- pmm plot fit ---- */

static int parse_equation(const char *arg, unsigned *mask)
{
	int e = pmm_term_eq_parse(arg);
	if (e < 0)
		return pmm_cli_usage_error("plot", "unknown equation '%s' (X, Y or N)", arg);
	*mask |= 1u << e;
	return 0;
}

static int fit_option(int ch, const char *arg, pmm_plot_fit_opts *fo, const char **model,
		      struct common *c)
{
	switch (ch) {
	case 'm': *model = arg; return 0;
	case 'e': return parse_equation(arg, &fo->equations);
	case O_ETA:
		if (parse_all_or_number(arg, &fo->eta))
			return pmm_cli_usage_error("plot", "--eta: expected a number or 'all', found '%s'", arg);
		return 0;
	case O_BETA:
		if (parse_all_or_number(arg, &fo->beta))
			return pmm_cli_usage_error("plot", "--beta: expected degrees or 'all', found '%s'", arg);
		return 0;
	case O_NORES: fo->residuals = 0; return 0;
	case O_FLAGGED: fo->include_flagged = 1; return 0;
	default: return common_option(c, ch, arg);
	}
}

static void fit_warnings(const pmm_plot_fit_info *info, const char *model)
{
	if (info->runs_flagged)
		fprintf(stderr, "pmm plot: %zu flagged run%s left out (--include-flagged shows them)\n",
			info->runs_flagged, info->runs_flagged == 1 ? "" : "s");
	if (info->runs_astern)
		fprintf(stderr, "pmm plot: %zu run%s of an astern block (eta < 0) left out: pmm fit --all "
				"fits them on their own, not on these curves\n",
			info->runs_astern, info->runs_astern == 1 ? "" : "s");
	if (info->no_model && model)
		fprintf(stderr, "pmm plot: %zu condition%s without a condition in %s (first h/T %g): test "
				"points only\n", info->no_model, info->no_model == 1 ? "" : "s", model,
			info->no_model_h_T);
}

static int plot_fit(int argc, char **argv)
{
	if (argc < 2 || argv[1][0] == '-')
		return pmm_cli_usage_error("plot", "fit: expected KIND (drift, rudder, sway, yaw, surge, arm)");
	int kind = pmm_plot_fit_kind_parse(argv[1]);
	if (kind < 0)
		return pmm_cli_usage_error("plot", "fit: unknown KIND '%s' (drift, rudder, sway, yaw, surge, arm)",
					   argv[1]);
	pmm_plot_fit_opts fo;
	pmm_plot_fit_opts_default(&fo, kind);
	struct common c = {0};
	snprintf(c.default_output, sizeof c.default_output, "plot-%s.svg", argv[1]);
	const char *model_path = NULL;
	int ch, code;
	optind = 1;
	while ((ch = getopt_long(argc - 1, argv + 1, "m:e:o:vh", longopts, NULL)) != -1) {
		if (ch == 'h') {
			fputs(usage_text, stdout);
			return pmm_cli_flush_stdout();
		}
		if (ch == O_UNIT || ch == O_TRIALS)
			return pmm_cli_usage_error("plot", "fit: --unit and --trials are manoeuvre options");
		if ((code = fit_option(ch, optarg, &fo, &model_path, &c)))
			return code;
	}
	if (optind != argc - 2)
		return pmm_cli_usage_error("plot", "fit: expected one HARMONICS_CSV file");
	if ((code = check_output_name(&c)))
		return code;
	pmm_error err = {0};
	pmm_error_clear(&err);
	pmm_model *m = NULL;
	int st;
	if (model_path && (st = pmm_model_read(model_path, &m, &err)) != PMM_OK)
		return pmm_cli_report("plot", st, &err);
	pmm_plot *p;
	pmm_plot_fit_info info;
	st = pmm_plot_fit(argv[optind + 1], m, &fo, &p, &info, &err);
	pmm_model_free(m);
	if (st != PMM_OK)
		return pmm_cli_report("plot", st, &err);
	fit_warnings(&info, model_path);
	code = write_figure(p, &c);
	pmm_plot_free(p);
	return code;
}

/* ---- pmm plot manoeuvre ---- */

static int man_option(int ch, const char *arg, pmm_plot_man_opts *mo, struct common *c)
{
	switch (ch) {
	case O_UNIT:
		if ((mo->unit = pmm_plot_length_unit_parse(arg)) < 0)
			return pmm_cli_usage_error("plot", "--unit: m, km or L, found '%s'", arg);
		return 0;
	case O_TRIALS: mo->trials = arg; return 0;
	default: return common_option(c, ch, arg);
	}
}

static int plot_manoeuvre(int argc, char **argv)
{
	if (argc < 2 || argv[1][0] == '-')
		return pmm_cli_usage_error("plot", "manoeuvre: expected KIND (track, history, zigzag, spiral)");
	int kind = pmm_plot_man_kind_parse(argv[1]);
	if (kind < 0)
		return pmm_cli_usage_error("plot", "manoeuvre: unknown KIND '%s' (track, history, zigzag, "
					   "spiral)", argv[1]);
	pmm_plot_man_opts mo;
	pmm_plot_man_opts_default(&mo, kind);
	struct common c = {0};
	snprintf(c.default_output, sizeof c.default_output, "plot-%s.svg", argv[1]);
	int ch, code;
	optind = 1;
	while ((ch = getopt_long(argc - 1, argv + 1, "o:vh", longopts, NULL)) != -1) {
		if (ch == 'h') {
			fputs(usage_text, stdout);
			return pmm_cli_flush_stdout();
		}
		if (ch == 'm' || ch == 'e' || ch == O_ETA || ch == O_BETA || ch == O_NORES || ch == O_FLAGGED)
			return pmm_cli_usage_error("plot", "manoeuvre: that option belongs to pmm plot fit");
		if ((code = man_option(ch, optarg, &mo, &c)))
			return code;
	}
	if (optind >= argc - 1)
		return pmm_cli_usage_error("plot", "manoeuvre: expected one or more SIM_CSV files");
	if ((code = check_output_name(&c)))
		return code;
	pmm_error err = {0};
	pmm_error_clear(&err);
	pmm_plot *p;
	int st = pmm_plot_manoeuvre((const char *const *)argv + optind + 1, (size_t)(argc - 1 - optind),
				    &mo, &p, &err);
	if (st != PMM_OK)
		return pmm_cli_report("plot", st, &err);
	code = write_figure(p, &c);
	pmm_plot_free(p);
	return code;
}

/* ---- pmm plot sensitivity, replay, rows: one table, one figure ---- */

static int plot_table(int argc, char **argv, const char *sub, const char *what,
		      int (*draw)(const char *, pmm_plot **, pmm_error *))
{
	struct common c = {0};
	snprintf(c.default_output, sizeof c.default_output, "plot-%s.svg", sub);
	int ch, code;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "o:vh", longopts, NULL)) != -1) {
		if (ch == 'h') {
			fputs(usage_text, stdout);
			return pmm_cli_flush_stdout();
		}
		if (ch != 'o' && ch != 'v' && ch != O_TITLE && ch != O_SIZE)
			return pmm_cli_usage_error("plot", "%s: takes -o, --title, --size and -v only", sub);
		if ((code = common_option(&c, ch, optarg)))
			return code;
	}
	if (optind != argc - 1)
		return pmm_cli_usage_error("plot", "%s: expected one %s", sub, what);
	if ((code = check_output_name(&c)))
		return code;
	pmm_error err = {0};
	pmm_error_clear(&err);
	pmm_plot *p;
	int st = draw(argv[optind], &p, &err);
	if (st != PMM_OK)
		return pmm_cli_report("plot", st, &err);
	code = write_figure(p, &c);
	pmm_plot_free(p);
	return code;
}

/* ---- pmm plot devices ---- */

static int plot_devices(void)
{
	static const char *const names[PMM_PLOT_FORMAT_COUNT] = {"svg", "pdf", "png"};
	for (int f = 0; f < PMM_PLOT_FORMAT_COUNT; f++) {
		const char *dev = pmm_plot_device(f);
		printf("%s %s\n", names[f], dev ? dev : "(none installed)");
	}
	return pmm_cli_flush_stdout();
}

int cmd_plot(int argc, char **argv)
{
	if (argc < 2)
		return pmm_cli_usage_error("plot", "expected fit, manoeuvre, sensitivity, rows or devices");
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
		fputs(usage_text, stdout);
		return pmm_cli_flush_stdout();
	}
	if (!strcmp(argv[1], "fit"))
		return plot_fit(argc - 1, argv + 1);
	if (!strcmp(argv[1], "manoeuvre") || !strcmp(argv[1], "maneuver"))
		return plot_manoeuvre(argc - 1, argv + 1);
	if (!strcmp(argv[1], "sensitivity"))
		return plot_table(argc - 1, argv + 1, "sensitivity", "SENSITIVITY_CSV (pmm sensitivity -f csv)",
				  pmm_plot_sensitivity);
	if (!strcmp(argv[1], "replay"))
		return plot_table(argc - 1, argv + 1, "replay", "SERIES_CSV (pmm replay -o series)", pmm_plot_replay);
	if (!strcmp(argv[1], "rows"))
		return plot_table(argc - 1, argv + 1, "rows", "ROWS_CSV (pmm fit --write-rows)", pmm_plot_rows);
	if (!strcmp(argv[1], "devices") && argc == 2)
		return plot_devices();
	return pmm_cli_usage_error("plot", "unknown subcommand '%s' (fit, manoeuvre, sensitivity, replay, rows, devices)", argv[1]);
}
