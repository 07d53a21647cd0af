/* Helpers shared by the pmm commands: strict option parsing, error reports
 * with the exit-code policy (2 bad input/usage, 1 failed computation), and a
 * checked flush of stdout so that a failed write is never silent. */
#include "commands.h"

#include <pmm/analysis.h>
#include <pmm/campaignfit.h>
#include <pmm/parallel.h>

#include <errno.h>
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
		snprintf(buf, sizeof buf, "%s", pmm_strerror(status));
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

int pmm_cli_parse_threads(const char *cmd, const char *s, int *n)
{
	long v;
	if (pmm_cli_parse_int(s, 1, PMM_MAX_THREADS, &v))
		return pmm_cli_usage_error(cmd, "--threads: a whole number from 1 to %d", PMM_MAX_THREADS);
	*n = (int)v;
	return 0;
}

int pmm_cli_parse_format(const char *cmd, const char *s, enum pmm_cli_fmt *fmt)
{
	if (!strcmp(s, "csv"))
		*fmt = FMT_CSV;
	else if (!strcmp(s, "text"))
		*fmt = FMT_TEXT;
	else if (!strcmp(s, "markdown") || !strcmp(s, "md"))
		*fmt = FMT_MD;
	else
		return pmm_cli_usage_error(cmd, "unknown format '%s' (csv, text or markdown)", s);
	return 0;
}

int pmm_cli_parse_procedure(const char *cmd, const char *s, int *procedure)
{
	if (!strcmp(s, "sequential"))
		*procedure = PMM_FIT_SEQUENTIAL;
	else if (!strcmp(s, "joint"))
		*procedure = PMM_FIT_JOINT;
	else
		return pmm_cli_usage_error(cmd, "--procedure: unknown procedure '%s' (sequential or joint)", s);
	return 0;
}

void pmm_cli_run_notes(const char *cmd, const pmm_run_result *res, size_t n)
{
	/* why the channel checks flagged a run: the channel, the time, the values */
	for (size_t i = 0; i < n; i++)
		if (res[i].quality[0]) {
			char flags[160];
			fprintf(stderr, "pmm %s: run '%s' flagged %s: %s\n", cmd, res[i].id,
				pmm_flags_text(res[i].flags, flags, sizeof flags), res[i].quality);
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
