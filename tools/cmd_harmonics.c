/* pmm harmonics: one row per run of a campaign: steady means (modes A, B) or
 * first-harmonic in-phase and out-of-phase components (modes C-F) of X', Y',
 * N', with the kinematic amplitudes and quality flags; or, with --linear, the
 * linear derivatives of pure sway and pure yaw per condition. Runs are
 * analysed on --threads threads (the output does not depend on them); the
 * table is written only when every run succeeded (or, with --keep-going,
 * marked incomplete). */
#include "commands.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/report.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

static const char usage_text[] =
	"Usage: pmm harmonics [OPTIONS] CAMPAIGN\n"
	"Analyse every run of a PMM campaign (an INI file, docs/campaign-format.md):\n"
	"steady means and standard deviations for modes A and B, first-harmonic\n"
	"in-phase and out-of-phase components for modes C-F, of X', Y', N' in the\n"
	"prime system, with the motion amplitudes and a quality verdict per run.\n"
	"\n"
	"Options:\n"
	"  -f, --format FMT   csv (default: one table, header row first, units in the\n"
	"                     column names, shortest round-trip numbers, empty for\n"
	"                     what does not apply; docs/outputs.md), text or markdown\n"
	"                     (for people; coefficients x 1e5)\n"
	"      --comments     csv: the provenance and conventions as '#' lines above\n"
	"                     the header (pandas comment='#', R comment.char='#')\n"
	"  -l, --linear       print the linear derivatives from pure sway (Y'v, Y'v.,\n"
	"                     N'v, N'v.) and pure yaw (Y'r, Y'r., N'r, N'r.) instead\n"
	"  -r, --run ID       analyse only this run (may be repeated)\n"
	"  -k, --keep-going   analyse the other runs when one fails; the table is then\n"
	"                     marked incomplete and the exit code is still 2\n"
	"  -j, --threads N    analyse N runs at once (default: the online cores); the\n"
	"                     output is the same for any N\n"
	"  -h, --help         this help\n"
	"\n"
	"Conventions (docs/harmonics.md): X' = X/(0.5 rho U^2 L^2), N' = N/(0.5 rho U^2 L^3),\n"
	"v' = v/U, r' = r L/U with U the mean carriage speed and L = Lpp. Sway and surge\n"
	"phases refer to the measured displacement y0 = y0a sin(wt) (in-phase = sine),\n"
	"yaw phases to the measured yaw angle psi = psia cos(wt) (in-phase = cosine).\n"
	"The header says whether the model's inertia was removed from the forces.\n"
	"\n"
	"Quality flags (column flags; docs/harmonics.md): frequency, snr, harmonics,\n"
	"trend, amplitude, irregular, short, mode, and the channel checks of every force\n"
	"channel (X included) and the rudder: spike (a sample beyond 10 robust sd of its\n"
	"fit), dead (a force the mode predicts is 0, or frozen), nonfinite (an\n"
	"overflowing statistic); their reason goes to stderr. A run whose channels\n"
	"contradict its mode (a rudder angle in a static drift run: mode G; a yaw rate\n"
	"in a static run: mode H; motion in a steady run, none in a dynamic one) is\n"
	"refused.\n"
	"\n"
	"Exit status: 0 ok, 1 a failed computation or write, 2 bad usage or bad input.\n";


struct opts {
	pmm_report_format fmt;
	int linear, keep_going, nthreads, comments;
	char **only;
	int nonly;
};

static int selected(const struct opts *o, const char *id)
{
	if (o->nonly == 0)
		return 1;
	for (int i = 0; i < o->nonly; i++)
		if (!strcmp(o->only[i], id))
			return 1;
	return 0;
}

static const char *inertia_text(const pmm_campaign *c)
{
	if (!c->forces_include_inertia)
		return "forces as logged: the log holds hydrodynamic forces (no model inertia in them)";
	if (c->remove_inertia)
		return "forces are hydrodynamic: the model's inertia (m, Iz, xG) was removed from the logged forces";
	return "forces INCLUDE the model's inertia (not removed): dynamic components are hydrodynamic minus rigid-body";
}

/* The provenance and conventions: '#' lines for text and CSV (CSV only with
 * --comments), paragraphs for Markdown (a blank line after each, or they
 * run together). */
static void preamble(const pmm_campaign *c, const char *lead)
{
	const char *end = lead[0] ? "\n" : "\n\n";
	printf("%spmm %s harmonics: campaign '%s', model '%s', Lpp = %.6g m, rho = %.6g kg/m^3%s", lead,
	       pmm_version(), c->name, c->ship.name, c->ship.lpp, c->ship.rho, end);
	printf("%sprime system (SNAME): X',Y' = F/(0.5 rho U^2 L^2), N' = N/(0.5 rho U^2 L^3), v' = v/U, "
	       "r' = r L/U, v.' = v. L/U^2, r.' = r. L^2/U^2; U = mean carriage speed%s", lead, end);
	printf("%sphases: sway/surge in-phase = sine of y0 = y0a sin(wt) (eq. 2); yaw in-phase = cosine of "
	       "psi = psia cos(wt) (eq. 3); steady runs: mean and sd, in = out = 0%s", lead, end);
	printf("%s%s%s", lead, inertia_text(c), end);
}

static void real(double v)
{
	putchar(',');
	pmm_number_put(stdout, v);
}

static void csv_row(const pmm_run_result *r)
{
	char flags[128];
	const pmm_component *cs[3] = {&r->X, &r->Y, &r->N};
	pmm_number_put_field(stdout, r->id);
	printf(",%c", r->mode);
	const double head[] = {r->h_T, r->U, r->Fn, r->omega_nominal, r->omega, r->omega_prime, r->periods};
	for (size_t j = 0; j < sizeof head / sizeof head[0]; j++)
		real(head[j]);
	printf(",%zu", r->nused);
	const double kin[] = {r->beta / DEG, r->delta / DEG, r->eta, r->sway_amp, r->yaw_amp / DEG, r->v_amp,
			      r->vdot_amp, r->r_amp, r->rdot_amp, r->u_amp, r->udot_amp};
	for (size_t j = 0; j < sizeof kin / sizeof kin[0]; j++)
		real(kin[j]);
	for (int j = 0; j < 3; j++) {
		real(cs[j]->mean);
		real(cs[j]->in);
		real(cs[j]->out);
	}
	for (int j = 0; j < 3; j++) {
		real(cs[j]->se_mean);
		real(cs[j]->se_in);
		real(cs[j]->se_out);
	}
	for (int j = 0; j < 3; j++)
		real(cs[j]->sd);
	real(r->Y.snr);
	real(r->N.snr);
	real(r->X.snr_estimate);
	real(r->Y.snr_estimate);
	real(r->N.snr_estimate);
	real(fmax(r->Y.higher_share, r->N.higher_share));
	printf(",%s,", r->inertia_removed ? "removed" : (r->inertia_included ? "included" : "none"));
	pmm_number_put_field(stdout, pmm_analysis_flags_text(r->flags, flags, sizeof flags));
	putchar('\n');
}

static void csv_table(const pmm_campaign *c, const pmm_run_result *res, size_t n, int comments)
{
	if (comments)
		preamble(c, "# ");
	printf("run,mode,h_T,U [m/s],Fn,omega_nominal [rad/s],omega [rad/s],omega' [-],periods,samples,"
	       "beta [deg],delta [deg],eta,y0a [m],psia [deg],v'a,v.'a,r'a,r.'a,u'a,u.'a,"
	       "X'0,X'in,X'out,Y'0,Y'in,Y'out,N'0,N'in,N'out,"
	       "se X'0,se X'in,se X'out,se Y'0,se Y'in,se Y'out,se N'0,se N'in,se N'out,"
	       "sd X',sd Y',sd N',snr Y',snr N',A1/se X',A1/se Y',A1/se N',higher share,inertia,flags\n");
	for (size_t i = 0; i < n; i++)
		csv_row(&res[i]);
}

static void people_table(const pmm_campaign *c, const pmm_run_result *res, size_t n, int md)
{
	const char *lead = md ? "" : "# ";
	preamble(c, lead);
	printf("%scoefficients x 1e5; beta, delta in deg; omega in rad/s; eta the propulsion ratio; "
	       "steady runs (A, B) have no frequency, periods, amplitudes or in/out components\n\n", lead);
	static const char *const cols[] = {"run", "mode", "h/T", "Fn", "eta", "omega", "periods", "beta",
					   "delta", "v'a", "r'a", "X'0", "Y'0", "Y'in", "Y'out",
					   "N'0", "N'in", "N'out", "flags"};
	const int ncol = (int)(sizeof cols / sizeof cols[0]);
	int wid = 9;  /* the run column: the longest id and a space */
	for (size_t i = 0; i < n; i++)
		if ((int)strlen(res[i].id) + 1 > wid)
			wid = (int)strlen(res[i].id) + 1;
	for (int j = 0; j < ncol; j++)
		if (md)
			printf("| %s ", cols[j]);
		else if (j < 2)
			printf("%-*s", j == 0 ? wid : 5, cols[j]);
		else
			printf(" %11s", cols[j]);  /* %.5g takes up to 11 characters */
	printf(md ? "|\n" : "\n");
	if (md) {
		for (int j = 0; j < ncol; j++)
			printf("|---");
		printf("|\n");
	}
	for (size_t i = 0; i < n; i++) {
		const pmm_run_result *r = &res[i];
		char flags[128], mode[2] = {(char)r->mode, 0};
		double v[] = {r->h_T, r->Fn, r->eta, r->omega, r->periods, r->beta / DEG, r->delta / DEG,
			      r->v_amp, r->r_amp, 1e5 * r->X.mean, 1e5 * r->Y.mean, 1e5 * r->Y.in,
			      1e5 * r->Y.out, 1e5 * r->N.mean, 1e5 * r->N.in, 1e5 * r->N.out};
		/* the columns of a dynamic run that a steady one has not */
		static const unsigned char dynamic_only[] = {0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 1, 1};
		const int steady = !pmm_mode_is_dynamic(r->mode);
		if (md)
			printf("| %s | %s ", r->id, mode);
		else
			printf("%-*s%-5s", wid, r->id, mode);
		for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
			/* r'a: a rotating arm's steady r' (mode H) */
			const int turn_r = j == 8 && r->r_amp != 0;
			if (steady && dynamic_only[j] && !turn_r)
				printf(md ? "| " : " %11s", "");
			else if (isnan(v[j]))
				printf(md ? "| - " : " %11s", "-");
			else
				printf(md ? "| %.5g " : " %11.5g", v[j]);
		}
		printf(md ? "| %s |\n" : " %11s\n", pmm_analysis_flags_text(r->flags, flags, sizeof flags));
	}
}

static void linear_table(const pmm_campaign *c, const pmm_linear *lin, size_t n, pmm_report_format fmt,
			 int comments)
{
	int inertia = 0;
	for (size_t i = 0; i < n; i++)
		inertia |= lin[i].inertia_included;
	const int md = fmt == PMM_REPORT_MARKDOWN;
	const char *lead = md ? "" : "# ";
	if (fmt != PMM_REPORT_CSV || comments) {
		preamble(c, lead);
		printf("%slinear derivatives from unflagged pure-sway (C) and zero-drift yaw (D) runs%s\n%s", lead,
		       fmt == PMM_REPORT_CSV ? "" : ", x 1e5", md ? "\n" : "");
	}
	/* a warning is not data: on stderr for CSV */
	if (inertia && fmt == PMM_REPORT_CSV)
		fprintf(stderr, "pmm harmonics: warning: forces include the inertia: Y'v. is Y'v.-m', Y'r is "
				"Y'r-m', N'r. is N'r.-I'z\n");
	else if (inertia)
		printf("%sWARNING: forces include the inertia: Y'v. is Y'v.-m', Y'r is Y'r-m', N'r. is N'r.-I'z\n%s",
		       lead, md ? "\n" : "");
	if (fmt == PMM_REPORT_TEXT)
		printf("\n");
	static const char *const cols[] = {"h_T", "Fn", "sway runs", "yaw runs", "Y'v", "Y'v.", "N'v",
					   "N'v.", "Y'r", "Y'r.", "N'r", "N'r."};
	const int ncol = 12;
	for (int j = 0; j < ncol; j++) {
		if (fmt == PMM_REPORT_CSV)
			printf("%s%s", j ? "," : "", cols[j]);
		else if (md)
			printf("| %s ", cols[j]);
		else
			printf("%10s", cols[j]);
	}
	printf(fmt == PMM_REPORT_MARKDOWN ? "|\n" : "\n");
	if (fmt == PMM_REPORT_MARKDOWN) {
		for (int j = 0; j < ncol; j++)
			printf("|---");
		printf("|\n");
	}
	for (size_t i = 0; i < n; i++) {
		const pmm_linear *l = &lin[i];
		double v[] = {l->yv, l->yvd, l->nv, l->nvd, l->yr, l->yrd, l->nr, l->nrd};
		if (fmt == PMM_REPORT_CSV) {
			pmm_number_put(stdout, l->h_T);
			real(l->Fn);
			printf(",%d,%d", l->nsway, l->nyaw);
			for (int j = 0; j < 8; j++)
				real(v[j]);
		} else {
			printf(fmt == PMM_REPORT_MARKDOWN ? "| %g | %g | %d | %d " : "%10g%10g%10d%10d", l->h_T, l->Fn,
			       l->nsway, l->nyaw);
			for (int j = 0; j < 8; j++)
				printf(fmt == PMM_REPORT_MARKDOWN ? "| %.5g " : "%10.5g", 1e5 * v[j]);
			if (fmt == PMM_REPORT_MARKDOWN)
				printf("|");
		}
		printf("\n");
	}
}

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"format", required_argument, NULL, 'f'}, {"linear", no_argument, NULL, 'l'},
		{"run", required_argument, NULL, 'r'},    {"keep-going", no_argument, NULL, 'k'},
		{"threads", required_argument, NULL, 'j'}, {"help", no_argument, NULL, 'h'},
		{"comments", no_argument, NULL, 'C'},     {NULL, 0, NULL, 0}};
	int ch;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "f:lr:kj:h", longopts, NULL)) != -1) {
		switch (ch) {
		case 'f':
			if (pmm_cli_parse_format("harmonics", optarg, PMM_CLI_FORMATS_TABLE, &o->fmt))
				return PMM_EXIT_USAGE;
			break;
		case 'l':
			o->linear = 1;
			break;
		case 'C':
			o->comments = 1;
			break;
		case 'r':
			o->only[o->nonly++] = optarg;
			break;
		case 'k':
			o->keep_going = 1;
			break;
		case 'j':
			if (pmm_cli_parse_threads("harmonics", optarg, &o->nthreads))
				return PMM_EXIT_USAGE;
			break;
		default:
			return pmm_cli_other_option("harmonics", ch, usage_text);
		}
	}
	if (optind != argc - 1)
		return pmm_cli_usage_error("harmonics", optind >= argc ? "missing CAMPAIGN file"
								       : "expected one CAMPAIGN file");
	return 0;
}

int cmd_harmonics(int argc, char **argv)
{
	struct opts o = {.fmt = PMM_REPORT_CSV, .nthreads = pmm_parallel_cores()};
	o.only = calloc((size_t)argc, sizeof *o.only);
	if (!o.only)
		return PMM_EXIT_FAIL;
	int st = parse_args(argc, argv, &o);
	if (st != 0) {
		free(o.only);
		return st < 0 ? pmm_cli_flush_stdout() : st;
	}
	pmm_error err = {0};
	pmm_campaign *c;
	st = pmm_campaign_read(argv[optind], &c, &err);
	if (st != PMM_OK) {
		free(o.only);
		return pmm_cli_report("harmonics", st, &err);
	}
	for (int i = 0; i < o.nonly; i++)
		if (!pmm_campaign_find_run(c, o.only[i])) {
			fprintf(stderr, "pmm harmonics: no run '%s' in %s\n", o.only[i], c->path);
			free(o.only);
			pmm_campaign_free(c);
			return PMM_EXIT_USAGE;
		}
	size_t nrun = c->nrun ? c->nrun : 1, n = 0, failed = 0;
	pmm_run_result *res = calloc(nrun, sizeof *res);
	unsigned char *want = calloc(nrun, 1);
	int *status = calloc(nrun, sizeof *status);
	pmm_error *errs = o.keep_going ? calloc(nrun, sizeof *errs) : NULL;
	int exit_code = PMM_EXIT_OK;
	if (!res || !want || !status || (o.keep_going && !errs)) {
		fprintf(stderr, "pmm harmonics: out of memory\n");
		exit_code = PMM_EXIT_FAIL;
		free(res);
		res = NULL;
	} else {
		for (size_t i = 0; i < c->nrun; i++)
			want[i] = (unsigned char)selected(&o, c->run[i].id);
		pmm_run_batch b = {want, o.nthreads, o.keep_going, res, status, errs};
		st = pmm_analysis_runs(c, &b, &err);
		/* the failures in run order, as a serial loop would report them;
		 * without --keep-going only the first */
		for (size_t i = 0; i < c->nrun && (o.keep_going || !failed); i++) {
			if (status[i] == PMM_OK) {
				if (n < i)
					res[n] = res[i];
				n++;
			} else if (status[i] != PMM_RUN_NOT_ANALYSED) {
				exit_code = pmm_cli_report("harmonics", status[i], errs ? &errs[i] : &err);
				failed++;
			}
		}
		pmm_cli_run_notes("harmonics", res, n);
		if (st != PMM_OK && !failed) /* the batch's own failure */
			exit_code = pmm_cli_report("harmonics", st, &err);
	}
	free(want);
	free(status);
	free(errs);
	if (res && (failed ? o.keep_going : exit_code == PMM_EXIT_OK)) {
		if (o.linear) {
			pmm_linear lin[64];
			size_t nlin = 0;
			if (pmm_analysis_quicklook(res, n, lin, 64, &nlin) != PMM_OK) {
				fprintf(stderr, "pmm harmonics: more than 64 conditions for --linear\n");
				exit_code = PMM_EXIT_USAGE;
			} else {
				linear_table(c, lin, nlin, o.fmt, o.comments);
			}
		} else if (o.fmt == PMM_REPORT_CSV) {
			csv_table(c, res, n, o.comments);
		} else {
			people_table(c, res, n, o.fmt == PMM_REPORT_MARKDOWN);
		}
		/* CSV stays one table: the mark goes to stderr */
		if (failed)
			fprintf(o.fmt == PMM_REPORT_CSV ? stderr : stdout, "%sINCOMPLETE: %zu run(s) failed, see the "
				"messages on stderr\n", o.fmt == PMM_REPORT_CSV ? "pmm harmonics: " : "# ", failed);
	}
	int wr = pmm_cli_flush_stdout();
	free(res);
	free(o.only);
	pmm_campaign_free(c);
	return exit_code ? exit_code : wr;
}
