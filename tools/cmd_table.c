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

int cmd_table(int argc, char **argv)
{
	static const struct option longopts[] = {
		{"equation", required_argument, NULL, 'e'}, {"show", required_argument, NULL, 's'},
		{"format", required_argument, NULL, 'f'},   {"h-t", required_argument, NULL, 'H'},
		{"fn", required_argument, NULL, 'F'},       {"output", required_argument, NULL, 'o'},
		{"help", no_argument, NULL, 'h'},           {NULL, 0, NULL, 0}};
	int eq = -1, show = PMM_TABLE_VALUES, ch;
	double h_t = NAN, fn = NAN;
	const char *output = NULL;
	pmm_report_opts ro;
	pmm_report_defaults(&ro);
	optind = 1;
	while ((ch = getopt_long(argc, argv, "e:f:o:h", longopts, NULL)) != -1) {
		switch (ch) {
		case 'e':
			eq = !strcmp(optarg, "X") ? PMM_EQ_X : !strcmp(optarg, "Y") ? PMM_EQ_Y : !strcmp(optarg, "N") ? PMM_EQ_N : -2;
			if (eq == -2)
				return pmm_cli_usage_error("table", "unknown equation '%s' (X, Y or N)", optarg);
			break;
		case 's':
			show = !strcmp(optarg, "values") ? PMM_TABLE_VALUES : !strcmp(optarg, "se") ? PMM_TABLE_SE
			       : !strcmp(optarg, "t") ? PMM_TABLE_T : -1;
			if (show < 0)
				return pmm_cli_usage_error("table", "unknown --show '%s' (values, se, t)", optarg);
			break;
		case 'f':
			if (pmm_cli_parse_format("table", optarg, PMM_CLI_FORMATS_ALL, &ro.format))
				return PMM_EXIT_USAGE;
			break;
		case 'H':
			if (pmm_cli_parse_double(optarg, &h_t) || !(h_t > 1))
				return pmm_cli_usage_error("table", "expected h/T > 1, found '%s'", optarg);
			break;
		case 'F':
			if (pmm_cli_parse_double(optarg, &fn) || !(fn > 0))
				return pmm_cli_usage_error("table", "expected a Froude number > 0, found '%s'", optarg);
			break;
		case 'o':
			output = optarg;
			break;
		case 'h':
			fputs(usage_text, stdout);
			return pmm_cli_flush_stdout();
		default:
			return pmm_cli_usage_error("table", "bad option");
		}
	}
	if (optind != argc - 1)
		return pmm_cli_usage_error("table", "expected one MODEL file");
	if (output && isnan(h_t))
		return pmm_cli_usage_error("table", "--output goes with --h-t");
	pmm_error err = {0};
	pmm_model *m;
	int st = pmm_model_read(argv[optind], &m, &err);
	if (st != PMM_OK)
		return pmm_cli_report("table", st, &err);
	char note[300];
	snprintf(note, sizeof note, "pmm %s table of %s; prime system (SNAME)", pmm_version(), argv[optind]);
	if (!isnan(h_t)) {
		/* the first ahead condition's Fn (an astern block may come first) */
		for (size_t k = 0; isnan(fn) && k < pmm_model_condition_count(m); k++)
			if (pmm_model_condition(m, k)->regime == PMM_REGIME_AHEAD)
				fn = pmm_model_condition(m, k)->Fn;
		if (isnan(fn))
			fn = 0;
		pmm_model *r;
		int outside;
		st = pmm_model_interpolate(m, h_t, fn, PMM_REGIME_AHEAD, &r, &outside, &err);
		if (st != PMM_OK) {
			pmm_model_free(m);
			return pmm_cli_report("table", st, &err);
		}
		/* the astern block too, when the model has one: the stopping
		 * manoeuvres at the new depth need it */
		for (size_t k = 0; k < pmm_model_condition_count(m); k++) {
			const pmm_condition *ac = pmm_model_condition(m, k);
			if (ac->regime != PMM_REGIME_ASTERN)
				continue;
			int aout = 0;
			pmm_error aerr = {0};
			int ast = pmm_model_interpolate_add(m, h_t, ac->Fn, PMM_REGIME_ASTERN, r, &aout, &aerr);
			if (ast == PMM_ENOTFOUND || ast == PMM_EDATA) {
				/* nothing to interpolate from (r is unchanged): the model stops without */
				fprintf(stderr, "pmm table: warning: no astern block at h/T %g: %s\n", h_t, aerr.text);
			} else if (ast != PMM_OK) {
				pmm_model_free(r);
				pmm_model_free(m);
				return pmm_cli_report("table", ast, &aerr);
			} else if (aout && !outside)
				fprintf(stderr, "pmm table: warning: the astern block is extrapolated to h/T %g\n",
					h_t);
			break;
		}
		pmm_model_free(m);
		if (outside)
			fprintf(stderr, "pmm table: warning: h/T %g is outside the tested depths: the model is "
					"extrapolated linearly in T/h\n", h_t);
		m = r;
		snprintf(note, sizeof note, "pmm %s table: %s interpolated to h/T %g (linear in T/h)%s",
			 pmm_version(), argv[optind], h_t, outside ? ", EXTRAPOLATED" : "");
		if (output) {
			/* under a temporary name, renamed when complete (as pmm fit -o):
			 * a failed write leaves no half-written model behind */
			char tmp[4096];
			if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", output) >= sizeof tmp)
				st = pmm_error_set(&err, PMM_EIO, output, 0, 0, "path too long");
			else
				st = pmm_model_write(m, tmp, &err);
			if (st == PMM_OK && rename(tmp, output) != 0)
				st = pmm_error_set(&err, PMM_EIO, output, 0, 0, "cannot rename %s into place", tmp);
			if (st != PMM_OK) {
				remove(tmp);
				pmm_model_free(m);
				int code = pmm_cli_report("table", st, &err);
				return st == PMM_EIO ? PMM_EXIT_FAIL : code;  /* the input was good */
			}
		}
	}
	ro.note = note;
	int code = PMM_EXIT_OK;
	const int csv = ro.format == PMM_REPORT_CSV;
	for (int e = 0; e < 3; e++) {
		if (eq >= 0 && e != eq)
			continue;
		/* CSV: the equations in one table, one header (docs/outputs.md) */
		if (pmm_report_coefficients(stdout, m, e, show, &ro) != PMM_OK)
			code = PMM_EXIT_FAIL;
		if (csv)
			ro.no_header = 1;
		else
			printf("\n");
	}
	pmm_model_free(m);
	int wr = pmm_cli_flush_stdout();
	return code ? code : wr;
}
