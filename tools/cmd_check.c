/* pmm check: the dry run of a campaign. Per run: the file, which column
 * each channel resolved to with its unit and factor, the sampling rate and
 * its regularity, the duration, the motion cycles at the nominal frequency,
 * the mode and condition, and every warning and problem, of all runs at once
 * (lib/check.c), and the analysis's verdict on each run that reads: its
 * quality flags (a spike, a dead channel...) as a warning, a contradiction
 * of its mode as a problem. Exit 2 when a channel does not resolve, a log
 * cannot be read or the analysis refuses a run. */
#include "commands.h"

#include <pmm/analysis.h>
#include <pmm/check.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define G_ACCEL 9.80665

static const char usage_text[] =
	"Usage: pmm check [OPTIONS] CAMPAIGN\n"
	"Check a PMM campaign before analysing it: read every run's header and rows,\n"
	"resolve its channels ([channels] map, then the default names) and print, per\n"
	"run, the file, which column each channel comes from with its unit and factor\n"
	"(raw value * factor = SI), the sampling rate and its regularity, the duration,\n"
	"the motion cycles at the nominal frequency, the mode and condition, and every\n"
	"warning and problem. Each run that reads is then analysed as pmm harmonics\n"
	"would: its quality flags (docs/harmonics.md: a spike in a force or rudder\n"
	"channel, a dead channel...) are printed (`analysis:`) and, with the reason, as\n"
	"a warning; what the analysis refuses (a rudder angle in a static drift run...)\n"
	"is a problem. All problems of the campaign are reported in one run.\n"
	"\n"
	"Options:\n"
	"  -f, --format FMT   text (default), markdown, or csv (one row per item:\n"
	"                     run,file,mode,h_T,item,column,unit,unit_from,factor,value,text)\n"
	"  -h, --help         this help\n"
	"\n"
	"Exit status: 0 every run can be analysed (warnings may remain), 1 a failed\n"
	"write, 2 bad usage, a channel that does not resolve, a log that cannot be read,\n"
	"or a run the analysis refuses.\n";

static const char *delimiter_name(char d)
{
	switch (d) {
	case ',': return "comma";
	case ';': return "semicolon";
	case '\t': return "tab";
	case ' ': return "whitespace";
	default: return "?";
	}
}

/* A CSV field: quoted when it holds a comma, a quote or a line break. */
static void csv_text(const char *s)
{
	if (!strpbrk(s, ",\"\n\r")) {
		fputs(s, stdout);
		return;
	}
	putchar('"');
	for (; *s; s++) {
		if (*s == '"')
			putchar('"');
		putchar(*s);
	}
	putchar('"');
}

static void csv_item(const pmm_check_run *cr, const char *item, const char *column, const char *unit,
		     const char *from, double factor, double value, const char *text)
{
	const pmm_run *r = cr->run;
	csv_text(r->id);
	putchar(',');
	csv_text(r->file);
	printf(",%c,%.17g,", r->mode, r->h_T);
	csv_text(item);
	putchar(',');
	csv_text(column ? column : "");
	putchar(',');
	csv_text(unit ? unit : "");
	putchar(',');
	csv_text(from ? from : "");
	if (isnan(factor))
		printf(",");
	else
		printf(",%.17g", factor);
	if (isnan(value))
		printf(",");
	else
		printf(",%.17g", value);
	putchar(',');
	csv_text(text ? text : "");
	putchar('\n');
}

static void csv_report(const pmm_check_report *rep)
{
	printf("run,file,mode,h_T,item,column,unit,unit_from,factor,value,text\n");
	for (size_t i = 0; i < rep->nrun; i++) {
		const pmm_check_run *cr = &rep->run[i];
		for (int id = 0; id < PMM_CH_COUNT; id++) {
			const pmm_check_channel *ch = &cr->ch[id];
			if (ch->field <= 0 && !ch->derived)
				continue;
			char item[48];
			snprintf(item, sizeof item, "channel %s", pmm_campaign_channel_key(id));
			csv_item(cr, item, ch->column, ch->unit, ch->unit_from, ch->factor, ch->field, NULL);
		}
		if (cr->nrow) {
			csv_item(cr, "samples", NULL, NULL, NULL, NAN, (double)cr->nrow, NULL);
			csv_item(cr, "rate", NULL, "Hz", NULL, NAN, cr->rate, NULL);
			csv_item(cr, "regularity", NULL, "-", NULL, NAN, cr->jitter,
				 "max |dt - median dt| / median dt");
			csv_item(cr, "duration", NULL, "s", NULL, NAN, cr->duration, NULL);
			if (pmm_mode_is_dynamic(cr->run->mode))
				csv_item(cr, "cycles", NULL, "-", NULL, NAN, cr->cycles,
					 "at the nominal frequency");
		}
		if (cr->note[0])
			csv_item(cr, "preprocessing", NULL, NULL, NULL, NAN, NAN, cr->note);
		if (cr->analysed) {
			char flags[160];
			csv_item(cr, "flags", NULL, NULL, NULL, NAN, (double)cr->flags,
				 pmm_analysis_flags_text(cr->flags, flags, sizeof flags));
		}
		for (size_t k = 0; k < cr->nwarning; k++)
			csv_item(cr, "warning", NULL, NULL, NULL, NAN, NAN, cr->warning[k]);
		for (size_t k = 0; k < cr->nproblem; k++)
			csv_item(cr, "problem", NULL, NULL, NULL, NAN, NAN, cr->problem[k]);
	}
}

static void people_report(const pmm_campaign *c, const pmm_check_report *rep, int md)
{
	if (md)
		printf("# pmm check: %s\n\n", c->name);
	else
		printf("pmm check: campaign '%s' (%s), %zu runs\n", c->name, c->path, rep->nrun);
	for (size_t i = 0; i < rep->nrun; i++) {
		const pmm_check_run *cr = &rep->run[i];
		const pmm_run *r = cr->run;
		const char *verdict = cr->nproblem ? "PROBLEM" : cr->nwarning ? "warning" : "ok";
		char file[PMM_PATH_MAX + 64];
		if (pmm_run_is_table(r))
			snprintf(file, sizeof file, "none: a steady-force table row (%s line %ld)", r->source, r->table.line);
		else
			snprintf(file, sizeof file, "%s", r->file);
		if (md) {
			printf("## run %s: %s\n\n", r->id, verdict);
			printf("- file: `%s`\n- mode %c (%s), h/T %g, speed %.6g m/s (Fn %.4f)", file, r->mode,
			       pmm_mode_name(r->mode), r->h_T, r->speed, r->speed / sqrt(G_ACCEL * c->ship.lpp));
		} else {
			printf("\nrun %s: %s\n  file %s\n  mode %c (%s), h/T %g, speed %.6g m/s (Fn %.4f)", r->id,
			       verdict, file, r->mode, pmm_mode_name(r->mode), r->h_T, r->speed,
			       r->speed / sqrt(G_ACCEL * c->ship.lpp));
		}
		if (pmm_mode_is_dynamic(r->mode))
			printf(", omega %.6g rad/s", r->omega);
		printf("\n");
		if (r->input != PMM_INPUT_LOG)
			printf(md ? "- input: %s\n" : "  input: %s\n",
			       r->input == PMM_INPUT_CYCLE ? "one averaged cycle (analysed whole, at the nominal frequency)"
							  : "Fourier coefficients (one cycle built from them)");
		if (cr->delimiter) {
			char head[48];
			if (cr->header_line)
				snprintf(head, sizeof head, "on line %ld", cr->header_line);
			else
				snprintf(head, sizeof head, "none (columns by number)");
			printf(md ? "- layout: header %s, %s-separated%s%s\n" : "  layout: header %s, %s-separated%s%s\n",
			       head, delimiter_name(cr->delimiter), r->logs.decimal == ',' ? ", decimal comma" : "",
			       cr->bom ? ", UTF-8 byte-order mark" : "");
		}
		int any = 0;
		for (int id = 0; id < PMM_CH_COUNT; id++) {
			const pmm_check_channel *ch = &cr->ch[id];
			if (ch->field <= 0 && !ch->derived)
				continue;
			if (!any++) {
				if (md)
					printf("\n| channel | column | field | unit | unit from | factor to SI | found by |\n"
					       "| --- | --- | --- | --- | --- | --- | --- |\n");
				else
					printf("  %-14s %-22s %5s  %-8s %-13s %-14s %s\n", "channel", "column", "field",
					       "unit", "unit from", "factor to SI", "found by");
			}
			char field[16];
			snprintf(field, sizeof field, ch->derived ? "-" : "%d", ch->field);
			const char *by = ch->found_by;
			if (md)
				printf("| %s | `%s` | %s | %s | %s | %.9g | %s |\n", pmm_campaign_channel_key(id), ch->column,
				       field, ch->unit, ch->unit_from, ch->factor, by);
			else
				printf("  %-14s %-22s %5s  %-8s %-13s %-14.9g %s\n", pmm_campaign_channel_key(id), ch->column,
				       field, ch->unit, ch->unit_from, ch->factor, by);
		}
		if (any && md)
			printf("\n");
		if (cr->nrow && !(cr->rate > 0)) {
			printf(md ? "- %zu samples over %.6g s (no sampling rate: see the problem)\n"
				  : "  %zu samples over %.6g s (no sampling rate: see the problem)\n",
			       cr->nrow, cr->duration);
		} else if (cr->nrow) {
			printf(md ? "- %zu samples at %.6g Hz (steps within %.3g %% of the median), %.6g s from t = %.6g s"
				  : "  %zu samples at %.6g Hz (steps within %.3g %% of the median), %.6g s from t = %.6g s",
			       cr->nrow, cr->rate, 100 * cr->jitter, cr->duration, cr->t_start);
			if (pmm_mode_is_dynamic(r->mode))
				printf(", %.4g cycles at the nominal frequency", cr->cycles);
			printf("\n");
		}
		if (cr->note[0])
			printf(md ? "- preprocessing: %s\n" : "  preprocessing: %s\n", cr->note);
		if (cr->analysed) {
			char flags[160];
			printf(md ? "- analysis: %s\n" : "  analysis: %s\n", pmm_analysis_flags_text(cr->flags, flags, sizeof flags));
		}
		for (size_t k = 0; k < cr->nwarning; k++)
			printf(md ? "- **warning**: %s\n" : "  warning: %s\n", cr->warning[k]);
		for (size_t k = 0; k < cr->nproblem; k++)
			printf(md ? "- **problem**: %s\n" : "  problem: %s\n", cr->problem[k]);
		if (md)
			printf("\n");
	}
	printf(md ? "\n**%zu problem(s), %zu warning(s); %zu run(s) with channels that do not resolve**\n"
		  : "\n%zu problem(s), %zu warning(s); %zu run(s) with channels that do not resolve\n",
	       rep->nproblem, rep->nwarning, rep->nunresolved);
}

int cmd_check(int argc, char **argv)
{
	static const struct option longopts[] = {
		{"format", required_argument, NULL, 'f'}, {"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
	pmm_report_format fmt = PMM_REPORT_TEXT;
	int ch;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "f:h", longopts, NULL)) != -1) {
		switch (ch) {
		case 'f':
			if (pmm_cli_parse_format("check", optarg, PMM_CLI_FORMATS_TABLE, &fmt))
				return PMM_EXIT_USAGE;
			break;
		case 'h':
			fputs(usage_text, stdout);
			return pmm_cli_flush_stdout();
		default:
			return pmm_cli_usage_error("check", "bad option");
		}
	}
	if (optind != argc - 1)
		return pmm_cli_usage_error("check", optind >= argc ? "missing CAMPAIGN file"
								   : "expected one CAMPAIGN file");
	pmm_error err = {0};
	pmm_campaign *c;
	int st = pmm_campaign_read(argv[optind], &c, &err);
	if (st != PMM_OK)
		return pmm_cli_report("check", st, &err);
	pmm_check_report *rep;
	st = pmm_check_campaign(c, &rep, &err);
	if (st != PMM_OK) {
		pmm_campaign_free(c);
		return pmm_cli_report("check", st, &err);
	}
	if (fmt == PMM_REPORT_CSV)
		csv_report(rep);
	else
		people_report(c, rep, fmt == PMM_REPORT_MARKDOWN);
	/* the problems on stderr too, where a script's log collects them */
	for (size_t i = 0; i < rep->nrun; i++)
		for (size_t k = 0; k < rep->run[i].nproblem; k++)
			fprintf(stderr, "pmm check: %s\n", rep->run[i].problem[k]);
	int code = pmm_cli_flush_stdout();
	if (code == PMM_EXIT_OK && rep->nproblem)
		code = PMM_EXIT_USAGE;
	pmm_check_report_free(rep);
	pmm_campaign_free(c);
	return code;
}
