/* pmm table: the coefficient tables of a model file in the layout of the
 * paper's Tables 3-5 (X, Y, N), for a fitted model or the reference models;
 * and, with --h-t, the model interpolated to another depth. */
#include "commands.h"

#include <pmm/interp.h>
#include <pmm/report.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm table [OPTIONS] MODEL\n"
	"Print the coefficient tables of a model file (docs/model-file.md) like the\n"
	"paper's Tables 3 (X), 4 (Y) and 5 (N): one row per term in the paper's\n"
	"notation, one column per condition (h/T, Fn), values x 1e5.\n"
	"\n"
	"A coefficient that includes an eta-child (eta constant over its runs, its note\n"
	"in the model file) gets a footnote under the table.\n"
	"\n"
	"Options:\n"
	"  -e, --equation EQ   only X, Y or N\n"
	"      --show WHAT     values (default), se or t in brackets\n"
	"  -f, --format FMT    text (default), markdown, csv or latex; csv is one tidy\n"
	"                      table of plain values (equation, h_T, Fn, regime, term,\n"
	"                      estimate, std_error, t_value; docs/outputs.md)\n"
	"      --h-t H         interpolate the model to h/T = H (linear in T/h between\n"
	"                      the tested depths; a warning outside their range)\n"
	"      --fn FN         the Froude number of the conditions to interpolate\n"
	"                      (default: that of the first ahead condition; the\n"
	"                      astern block, if the model has one, comes along)\n"
	"  -o, --output FILE   with --h-t: also write the interpolated model file\n"
	"  -h, --help          this help\n"
	"\n"
	"Exit status: 0 ok, 1 a failed computation or write, 2 bad usage or bad input.\n";

struct opts {
	const char *model, *output;
	int eq, show; /* eq: -1 for all three */
	double h_T, Fn;
	pmm_report_opts ro;
};

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"equation", required_argument, NULL, 'e'}, {"show", required_argument, NULL, 's'},
		{"format", required_argument, NULL, 'f'},   {"h-t", required_argument, NULL, 'H'},
		{"fn", required_argument, NULL, 'F'},       {"output", required_argument, NULL, 'o'},
		{"help", no_argument, NULL, 'h'},           {NULL, 0, NULL, 0}};
	int ch;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "e:f:o:h", longopts, NULL)) != -1) {
		switch (ch) {
		case 'e':
			if ((o->eq = pmm_term_eq_parse(optarg)) < 0)
				return pmm_cli_usage_error("table", "unknown equation '%s' (X, Y or N)", optarg);
			break;
		case 's':
			if ((o->show = pmm_report_show_parse(optarg)) < 0)
				return pmm_cli_usage_error("table", "unknown --show '%s' (values, se, t)", optarg);
			break;
		case 'f':
			if (pmm_cli_parse_format("table", optarg, PMM_CLI_FORMATS_ALL, &o->ro.format))
				return PMM_EXIT_USAGE;
			break;
		case 'H':
			if (pmm_cli_parse_double(optarg, &o->h_T) || !(o->h_T > 1))
				return pmm_cli_usage_error("table", "expected h/T > 1, found '%s'", optarg);
			break;
		case 'F':
			if (pmm_cli_parse_double(optarg, &o->Fn) || !(o->Fn > 0))
				return pmm_cli_usage_error("table", "expected a Froude number > 0, found '%s'", optarg);
			break;
		case 'o':
			o->output = optarg;
			break;
		default:
			return pmm_cli_other_option("table", ch, usage_text);
		}
	}
	if (optind != argc - 1)
		return pmm_cli_usage_error("table", "expected one MODEL file");
	if (o->output && isnan(o->h_T))
		return pmm_cli_usage_error("table", "--output goes with --h-t");
	o->model = argv[optind];
	return 0;
}

/* --h-t: *m replaced by the model at that depth (the library's rule), its
 * warnings on stderr and the report's note set. Returns an exit code. */
static int interpolate(const struct opts *o, pmm_model **m, char *note, size_t size)
{
	pmm_error err = {0};
	pmm_interp_depth info;
	pmm_model *r;
	int st = pmm_interp_model_depth(*m, o->h_T, o->Fn, &r, &info, &err);
	if (st != PMM_OK)
		return pmm_cli_report("table", st, &err);
	if (info.astern == PMM_INTERP_ASTERN_MISSING)
		fprintf(stderr, "pmm table: warning: no astern block at h/T %g: %s\n", o->h_T, info.astern_note);
	else if (info.astern == PMM_INTERP_ASTERN_DONE && info.astern_outside && !info.outside)
		fprintf(stderr, "pmm table: warning: the astern block is extrapolated to h/T %g\n", o->h_T);
	if (info.outside)
		fprintf(stderr, "pmm table: warning: h/T %g is outside the tested depths: the model is "
				"extrapolated linearly in T/h\n", o->h_T);
	pmm_model_free(*m);
	*m = r;
	snprintf(note, size, "pmm %s table: %s interpolated to h/T %g (linear in T/h)%s", pmm_version(), o->model,
		 o->h_T, info.outside ? ", EXTRAPOLATED" : "");
	return PMM_EXIT_OK;
}

/* --output: the interpolated model, written whole or not at all
 * (pmm_cli_model_write, as pmm fit -o). Returns an exit code. */
static int write_model(const pmm_model *m, const char *output)
{
	pmm_error err = {0};
	int st = pmm_cli_model_write(m, output, &err);
	if (st == PMM_OK)
		return PMM_EXIT_OK;
	int code = pmm_cli_report("table", st, &err);
	return st == PMM_EIO ? PMM_EXIT_FAIL : code; /* the input was good */
}

/* The tables of the equations asked for; CSV: in one table, one header
 * (docs/outputs.md). */
static int print_tables(const pmm_model *m, const struct opts *o, const char *note)
{
	pmm_report_opts ro = o->ro;
	ro.note = note;
	int code = PMM_EXIT_OK;
	for (int e = 0; e < 3; e++) {
		if (o->eq >= 0 && e != o->eq)
			continue;
		if (pmm_report_coefficients(stdout, m, e, o->show, &ro) != PMM_OK)
			code = PMM_EXIT_FAIL;
		if (ro.format == PMM_REPORT_CSV)
			ro.no_header = 1;
		else
			printf("\n");
	}
	return code;
}

int cmd_table(int argc, char **argv)
{
	struct opts o = {.eq = -1, .show = PMM_TABLE_VALUES, .h_T = NAN, .Fn = NAN};
	pmm_report_default(&o.ro);
	int code = parse_args(argc, argv, &o);
	if (code)
		return code < 0 ? pmm_cli_flush_stdout() : code;
	pmm_model *m;
	if ((code = pmm_cli_model_read("table", o.model, &m)))
		return code;
	char note[300];
	snprintf(note, sizeof note, "pmm %s table of %s; prime system (SNAME)", pmm_version(), o.model);
	if (!isnan(o.h_T)) {
		if ((code = interpolate(&o, &m, note, sizeof note)) == PMM_EXIT_OK && o.output)
			code = write_model(m, o.output);
		if (code != PMM_EXIT_OK) {
			pmm_model_free(m);
			return code;
		}
	}
	code = print_tables(m, &o, note);
	pmm_model_free(m);
	int wr = pmm_cli_flush_stdout();
	return code ? code : wr;
}
