/* Helpers shared by the pmm commands: strict option parsing, error reports
 * with the exit-code policy (2 bad input/usage, 1 failed computation), and a
 * checked flush of stdout so that a failed write is never silent. */
#include "commands.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/model.h>
#include <pmm/parallel.h>
#include <pmm/sim.h>

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

int pmm_cli_flush_stdout(void)
{
	if (fflush(stdout) != 0 || ferror(stdout)) {
		fprintf(stderr, "pmm: error writing to standard output\n");
		return PMM_EXIT_FAIL;
	}
	return PMM_EXIT_OK;
}

int pmm_cli_report(const char *cmd, int status, const pmm_error *err)
{
	char buf[PMM_ERROR_TEXT_MAX + PMM_ERROR_PATH_MAX + 64];
	if (err && err->code != PMM_OK)
		pmm_error_format(err, buf, sizeof buf);
	else
		snprintf(buf, sizeof buf, "%s", pmm_error_string(status));
	fprintf(stderr, "pmm %s: %s\n", cmd, buf);
	switch (status) {
	case PMM_EINVAL:
	case PMM_EIO:
	case PMM_EPARSE:
	case PMM_EDATA:
	case PMM_ERANGE:
	case PMM_ENOTFOUND:
		return PMM_EXIT_USAGE;
	default:
		return PMM_EXIT_FAIL;
	}
}

int pmm_cli_usage_error(const char *cmd, const char *fmt, ...)
{
	va_list ap;
	fprintf(stderr, "pmm %s: ", cmd);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fprintf(stderr, "\nTry 'pmm %s --help'.\n", cmd);
	return PMM_EXIT_USAGE;
}

int pmm_cli_parse_double(const char *s, double *out)
{
	if (!s || !*s)
		return -1;
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	if (errno || *end || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}

int pmm_cli_parse_int(const char *s, long lo, long hi, long *out)
{
	if (!s || !*s)
		return -1;
	char *end;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (errno || *end || v < lo || v > hi)
		return -1;
	*out = v;
	return 0;
}

int pmm_cli_number(const char *cmd, const char *opt, const char *arg, double *v)
{
	if (pmm_cli_parse_double(arg, v))
		return pmm_cli_usage_error(cmd, "%s: '%s' is not a number", opt, arg);
	return 0;
}

int pmm_cli_sail_option(const char *cmd, int ch, const char *arg, const char *usage, pmm_report_format *fmt,
			pmm_sim_config *cfg)
{
	switch (ch) {
	case 'f': return pmm_cli_parse_format(cmd, arg, PMM_CLI_FORMATS_TABLE, fmt);
	case PMM_CLI_SIM_RTOL: return pmm_cli_number(cmd, "--rtol", arg, &cfg->rtol);
	case PMM_CLI_SIM_RUDDER_RATE: return pmm_cli_number(cmd, "--rudder-rate", arg, &cfg->rudder_rate);
	case PMM_CLI_SIM_RUDDER_MAX: return pmm_cli_number(cmd, "--rudder-max", arg, &cfg->rudder_max);
	case PMM_CLI_SIM_ENGINE_TIME: return pmm_cli_number(cmd, "--engine-time", arg, &cfg->engine_time);
	case PMM_CLI_SIM_PAPER: cfg->paper_rigid_body = 1; return 0;
	case PMM_CLI_SIM_MODEL_SCALE: cfg->full_scale = 0; return 0;
	case PMM_CLI_SIM_STEPPER:
		if ((cfg->stepper = pmm_sim_stepper_parse(arg)) < 0)
			return pmm_cli_usage_error(cmd, "unknown stepper '%s' (rk8pd, rkf45 or rkck)", arg);
		return 0;
	default: return pmm_cli_other_option(cmd, ch, usage);
	}
}

int pmm_cli_other_option(const char *cmd, int ch, const char *usage)
{
	if (ch != 'h')
		return pmm_cli_usage_error(cmd, "bad option");
	fputs(usage, stdout);
	return -1;
}

int pmm_cli_choice(const char *s, const char *const *names, int n)
{
	for (int i = 0; i < n; i++)
		if (!strcmp(s, names[i]))
			return i;
	return -1;
}

int pmm_cli_operands(const char *cmd, int argc, char **argv, const char *what, const char **first,
		     const char **second)
{
	if (argc - optind != (second ? 2 : 1))
		return pmm_cli_usage_error(cmd, "expected %s", what);
	*first = argv[optind];
	if (second)
		*second = argv[optind + 1];
	return 0;
}

int pmm_cli_model_read(const char *cmd, const char *path, pmm_model **m)
{
	pmm_error err = {0};
	int st = pmm_model_read(path, m, &err);
	return st ? pmm_cli_report(cmd, st, &err) : 0;
}

int pmm_cli_parse_threads(const char *cmd, const char *s, int *n)
{
	long v;
	if (pmm_cli_parse_int(s, 1, PMM_MAX_THREADS, &v))
		return pmm_cli_usage_error(cmd, "--threads: a whole number from 1 to %d", PMM_MAX_THREADS);
	*n = (int)v;
	return 0;
}

int pmm_cli_parse_format(const char *cmd, const char *s, unsigned offered, pmm_report_format *fmt)
{
	/* the offered names in the order of the messages: csv, text, markdown, latex */
	static const pmm_report_format order[] = {PMM_REPORT_CSV, PMM_REPORT_TEXT, PMM_REPORT_MARKDOWN,
						  PMM_REPORT_LATEX};
	int f = pmm_report_format_parse(s);
	if (f >= 0 && (offered & PMM_CLI_FORMAT(f))) {
		*fmt = (pmm_report_format)f;
		return 0;
	}
	char list[64] = "";
	size_t n = 0, k = 0;
	for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
		n += (offered & PMM_CLI_FORMAT(order[i])) != 0;
	for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
		if (!(offered & PMM_CLI_FORMAT(order[i])))
			continue;
		size_t len = strlen(list);
		snprintf(list + len, sizeof list - len, "%s%s", k == 0 ? "" : k + 1 == n ? " or " : ", ",
			 pmm_report_format_name(order[i]));
		k++;
	}
	if (f < 0)
		return pmm_cli_usage_error(cmd, "unknown format '%s' (%s)", s, list);
	return pmm_cli_usage_error(cmd, "format '%s' is not offered here (%s)", s, list);
}

int pmm_cli_parse_procedure(const char *cmd, const char *s, int *procedure)
{
	int p = pmm_campaign_fit_procedure_parse(s);
	if (p < 0)
		return pmm_cli_usage_error(cmd, "--procedure: unknown procedure '%s' (sequential or joint)", s);
	*procedure = p;
	return 0;
}

int pmm_cli_model_write(const pmm_model *m, const char *path, pmm_error *err)
{
	char tmp[PATH_MAX + 8];
	if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "path too long");
	int st = pmm_model_write(m, tmp, err);
	if (st == PMM_OK && rename(tmp, path) != 0)
		st = pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot rename %s into place", tmp);
	if (st != PMM_OK)
		remove(tmp);
	return st;
}

int pmm_cli_ahead_condition(const pmm_model *m, double h_T, size_t *cond)
{
	for (size_t i = 0; i < pmm_model_condition_count(m); i++) {
		const pmm_condition *c = pmm_model_condition(m, i);
		if (c->regime == PMM_REGIME_AHEAD && (isnan(h_T) || fabs(c->h_T - h_T) < 1e-9)) {
			*cond = i;
			return 0;
		}
	}
	return -1;
}

int pmm_cli_fit_campaign(const char *cmd, const char *path, int procedure, int nthreads,
			 pmm_campaign **c, pmm_campaign_fit **f)
{
	pmm_error err = {0};
	*c = NULL;
	*f = NULL;
	int st = pmm_campaign_read(path, c, &err);
	if (st)
		return pmm_cli_report(cmd, st, &err);
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.procedure = procedure;
	fo.nthreads = nthreads;
	st = pmm_campaign_fit_run(*c, &fo, f, &err);
	if (st) {
		pmm_campaign_free(*c);
		*c = NULL;
		return pmm_cli_report(cmd, st, &err);
	}
	pmm_cli_run_notes(cmd, (*f)->run, (*f)->nrun);
	pmm_cli_fit_notes(cmd, *f);
	return 0;
}

int pmm_cli_sailed_condition(const pmm_campaign_fit *f, size_t k, int have_depth, double depth)
{
	/* an astern block is an overlay, sailed with its ahead condition */
	return f->cond[k].regime != PMM_REGIME_ASTERN && !(have_depth && fabs(f->cond[k].h_T - depth) > 1e-6);
}

void pmm_cli_run_notes(const char *cmd, const pmm_run_result *res, size_t n)
{
	/* why the channel checks flagged a run: the channel, the time, the values */
	for (size_t i = 0; i < n; i++)
		if (res[i].quality[0]) {
			char flags[160];
			fprintf(stderr, "pmm %s: run '%s' flagged %s: %s\n", cmd, res[i].id,
				pmm_analysis_flags_text(res[i].flags, flags, sizeof flags), res[i].quality);
		}
	for (size_t i = 0; i < n; i++) {
		if (!res[i].note[0])
			continue;
		size_t j = 0, more = 0;
		while (j < i && strcmp(res[j].note, res[i].note))
			j++;
		if (j < i) /* said with an earlier run */
			continue;
		for (j = i + 1; j < n; j++)
			more += !strcmp(res[j].note, res[i].note);
		if (more)
			fprintf(stderr, "pmm %s: note: run '%s' (and %zu more run%s): %s\n", cmd, res[i].id, more,
				more == 1 ? "" : "s", res[i].note);
		else
			fprintf(stderr, "pmm %s: note: run '%s': %s\n", cmd, res[i].id, res[i].note);
	}
}

void pmm_cli_fit_notes(const char *cmd, const pmm_campaign_fit *f)
{
	for (size_t k = 0; f && k < f->ncond; k++) {
		for (int eq = 0; eq < 3; eq++) {
			if (f->cond[k].eq_partial[eq][0])
				fprintf(stderr, "pmm %s: %s\n", cmd, f->cond[k].eq_partial[eq]);
			if (f->cond[k].eq_note[eq][0])
				fprintf(stderr, "pmm %s: %s\n", cmd, f->cond[k].eq_note[eq]);
		}
		if (f->cond[k].note[0])
			fprintf(stderr, "pmm %s: %s\n", cmd, f->cond[k].note);
		for (int eq = 0; eq < 3; eq++) /* eta-children folded into their parents */
			for (int s = 0; s < f->cond[k].nstage[eq]; s++) {
				const pmm_select_result *sr = f->cond[k].stage[eq][s].sel;
				for (size_t a = 0; sr && a < sr->n_eta_alias; a++) {
					char text[4 * PMM_TERM_TEXT_MAX + 160];
					pmm_select_eta_alias_text(&sr->eta_alias[a], eq, PMM_TERM_TEXT, text, sizeof text);
					fprintf(stderr, "pmm %s: %s, equation %c, %s stage: %s\n", cmd, f->cond[k].label,
						"XYN"[eq], f->cond[k].stage[eq][s].name, text);
				}
			}
	}
}
