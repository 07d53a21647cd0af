/* pmm identify: chosen coefficients of a model condition adjusted to
 * free-running records (and/or trial measures) by output-error least
 * squares, optionally with the PMM fit as a prior (the model file's values and
 * standard errors, diagonal; or the campaign fit's coefficients with their
 * full covariance); prints estimates, standard errors, how far each moved, the
 * correlation matrix, identifiability warnings and each record's errors
 * before and after, and writes the adjusted model atomically
 * (docs/identify.md). */
#include "commands.h"

#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/identify.h>
#include <pmm/model.h>
#include <pmm/replay.h>
#include <pmm/trials.h>
#include <pmm/version.h>

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char usage_text[] =
	"Usage: pmm identify [OPTIONS] --terms \"EQ:TERM ...\" MODEL [RECORD...]\n"
	"Adjust the chosen coefficients of a model condition so that the model sails\n"
	"the free-running RECORDs (docs/replay.md) as they were measured: output-error\n"
	"least squares (GSL trust-region Levenberg-Marquardt, Jacobian by finite\n"
	"differences of whole replays); docs/identify.md.\n"
	"\n"
	"Options:\n"
	"      --terms LIST    the coefficients, e.g. \"N:r N:v Y:v N:d\" (required)\n"
	"  -d, --depth H_T     model condition (default: the records' '# h/T', else\n"
	"                      the first ahead condition)\n"
	"      --prior         the model's values with their std_error as a prior\n"
	"                      (diagonal: correlations of the PMM fit not carried):\n"
	"                      every estimate says how far it moved in those units\n"
	"      --prior-campaign CAMPAIGN.ini\n"
	"                      the prior from the campaign fit (as pmm fit --all): its\n"
	"                      coefficients of the model's condition with their full\n"
	"                      covariance (correlations included); a term the fit did\n"
	"                      not choose is an error. The solver starts from MODEL\n"
	"      --procedure P   the campaign fit's: sequential (default) or joint\n"
	"      --trials FILE   trial measures as observations (rows at the condition's\n"
	"                      h/T with a trial value and an `uncertainty`)\n"
	"      --sigma LIST    channel standard deviations, e.g. psi=0.1,r=0.01,uv=0.02,xy=2\n"
	"                      (deg, deg/s, m/s, m at the records' scale; these are the\n"
	"                      defaults; 0 leaves a channel out)\n"
	"  -o, --output FILE   write the model with the estimates (atomically)\n"
	"  -f, --format FMT    text (default) or markdown\n"
	"      --max-iter N    solver iterations (50)\n"
	"  -h, --help          this help\n"
	"\n"
	"Exit status: 0 ok, 1 the identification failed, 2 bad usage or input.\n";

struct opts {
	pmm_report_format fmt;
	int have_depth;
	double depth;
	const char *model, *trials, *output, *terms, *campaign;
	int procedure, have_procedure;
	pmm_identify_opts id;
	char **records;
	int nrecords;
};

static int parse_sigma(const char *arg, pmm_identify_opts *o)
{
	char buf[256];
	snprintf(buf, sizeof buf, "%s", arg);
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		char *eq = strchr(tok, '=');
		double v;
		if (!eq || pmm_cli_parse_double(eq + 1, &v) || v < 0)
			return pmm_cli_usage_error("identify", "--sigma: '%s': expected NAME=VALUE >= 0", tok);
		*eq = '\0';
		if (!strcmp(tok, "psi"))
			o->sd_psi = v * M_PI / 180.0;
		else if (!strcmp(tok, "r"))
			o->sd_r = v * M_PI / 180.0;
		else if (!strcmp(tok, "uv"))
			o->sd_uv = v;
		else if (!strcmp(tok, "xy"))
			o->sd_xy = v;
		else
			return pmm_cli_usage_error("identify", "--sigma: unknown channel '%s' (psi, r, uv, xy)", tok);
	}
	return 0;
}

enum { O_TERMS = 256, O_PRIOR, O_TRIALS, O_SIGMA, O_ITER, O_CAMPAIGN, O_PROCEDURE };

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"terms", required_argument, NULL, O_TERMS}, {"depth", required_argument, NULL, 'd'},
		{"prior", no_argument, NULL, O_PRIOR}, {"trials", required_argument, NULL, O_TRIALS},
		{"sigma", required_argument, NULL, O_SIGMA}, {"output", required_argument, NULL, 'o'},
		{"format", required_argument, NULL, 'f'}, {"max-iter", required_argument, NULL, O_ITER},
		{"prior-campaign", required_argument, NULL, O_CAMPAIGN},
		{"procedure", required_argument, NULL, O_PROCEDURE},
		{"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
	*o = (struct opts){.fmt = PMM_REPORT_TEXT};
	pmm_identify_opts_default(&o->id);
	int ch, code;
	long n;
	pmm_report_format fmt;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "d:o:f:h", longopts, NULL)) != -1) {
		switch (ch) {
		case O_TERMS: o->terms = optarg; break;
		case O_PRIOR: o->id.prior = 1; break;
		case O_CAMPAIGN:
			o->campaign = optarg;
			o->id.prior = 1;
			break;
		case O_PROCEDURE:
			o->have_procedure = 1;
			if (pmm_cli_parse_procedure("identify", optarg, &o->procedure))
				return PMM_EXIT_USAGE;
			break;
		case O_TRIALS: o->trials = optarg; break;
		case O_SIGMA:
			if ((code = parse_sigma(optarg, &o->id)))
				return code;
			break;
		case O_ITER:
			if (pmm_cli_parse_int(optarg, 1, 10000, &n))
				return pmm_cli_usage_error("identify", "--max-iter: a whole number from 1 to 10000");
			o->id.max_iter = (int)n;
			break;
		case 'd':
			if (pmm_cli_parse_double(optarg, &o->depth) || !(o->depth > 0))
				return pmm_cli_usage_error("identify", "--depth: '%s' is not a number > 0", optarg);
			o->have_depth = 1;
			break;
		case 'o': o->output = optarg; break;
		case 'f':
			if (pmm_cli_parse_format("identify", optarg,
						 PMM_CLI_FORMAT(PMM_REPORT_TEXT) | PMM_CLI_FORMAT(PMM_REPORT_MARKDOWN), &fmt))
				return PMM_EXIT_USAGE;
			o->fmt = fmt;
			break;
		default:
			return pmm_cli_other_option("identify", ch, usage_text);
		}
	}
	if (!o->terms)
		return pmm_cli_usage_error("identify", "--terms is required, e.g. --terms \"N:r N:v\"");
	if (argc - optind < 1)
		return pmm_cli_usage_error("identify", "expected MODEL and RECORDs");
	o->model = argv[optind];
	o->records = argv + optind + 1;
	o->nrecords = argc - optind - 1;
	if (o->have_procedure && !o->campaign)
		return pmm_cli_usage_error("identify", "--procedure is the campaign fit's: give --prior-campaign");
	if (!o->nrecords && !o->trials)
		return pmm_cli_usage_error("identify", "give RECORDs, --trials or both");
	pmm_error err = {0};
	if (pmm_identify_parse_terms(o->terms, &o->id, &err))
		return pmm_cli_usage_error("identify", "--terms: %s", err.text);
	return 0;
}

/* Writes m to path through a temporary file in the same folder, renamed
 * over path only when complete (a reader never sees half a model). */
static int write_atomic(const pmm_model *m, const char *path)
{
	char tmp[4200];
	if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp.XXXXXX", path) >= sizeof tmp)
		return pmm_cli_usage_error("identify", "--output: name too long");
	int fd = mkstemp(tmp);
	if (fd < 0) {
		fprintf(stderr, "pmm identify: %s: cannot create a file beside it: %s\n", path, strerror(errno));
		return PMM_EXIT_FAIL;
	}
	/* the permissions a plain new file would get, not mkstemp's 0600 */
	mode_t mask = umask(0);
	umask(mask);
	if (fchmod(fd, 0666 & ~mask))
		fprintf(stderr, "pmm identify: %s: cannot set its permissions: %s\n", tmp, strerror(errno));
	close(fd);
	pmm_error err = {0};
	int st = pmm_model_write(m, tmp, &err);
	if (st || rename(tmp, path)) {
		remove(tmp);
		fprintf(stderr, "pmm identify: %s: %s\n", path, st ? err.text : strerror(errno));
		return PMM_EXIT_FAIL;
	}
	return PMM_EXIT_OK;
}

static const char *const qname[PMM_RQ_COUNT] = {"heading [deg]", "yaw rate [deg/s]", "speed [m/s]",
						"drift [deg]", "position [m]"};

static void report(const struct opts *o, const pmm_identify_result *r, const pmm_identify_trial *tr)
{
	int md = o->fmt == PMM_REPORT_MARKDOWN;
	const char *lead = md ? "" : "# ";
	printf("%sfit: %zu data residuals, chi^2 %.6g -> %.6g (%.3g per residual), %zu iterations%s; "
	       "condition number of the information %.3g%s\n", lead, r->nresid, r->chi2_before, r->chi2_after,
	       r->nresid ? r->chi2_after / (double)r->nresid : NAN, r->niter, r->converged ? "" : " (NOT converged)",
	       r->cond, r->near_singular ? " (NEAR-SINGULAR: the records cannot separate these coefficients)" : "");
	printf(md ? "\n| coefficient | model | prior | prior se | estimate | std error | moved [prior se] | data share | "
		    "warning |\n|---|---|---|---|---|---|---|---|---|\n"
		  : "\n%-14s %13s %13s %10s %13s %11s %10s %6s  %s\n", "coefficient", "model", "prior", "prior se",
	       "estimate", "std error", "moved[se]", "data", "warning");
	for (size_t j = 0; j < r->nterm; j++) {
		char t[PMM_TERM_TEXT_MAX], name[PMM_TERM_TEXT_MAX + 8], warn[160] = "";
		pmm_term_string(&o->id.term[j], t, sizeof t);
		snprintf(name, sizeof name, "%c'%s", "XYN"[o->id.eq[j]], t);
		if (r->flags[j] & PMM_ID_UNINFORMED)
			strcat(warn, "uninformed by the data; ");
		else if (r->flags[j] & PMM_ID_PRIOR_HEAVY)
			strcat(warn, "the prior carries most; ");
		if (r->flags[j] & PMM_ID_CORRELATED)
			strcat(warn, "|correlation| > 0.95; ");
		double bp = o->id.prior ? r->bp[j] : NAN, sp = o->id.prior ? r->se0[j] : NAN;
		printf(md ? "| %s | %.6g | %.6g | %.3g | %.6g | %.3g | %.3g | %.0f %% | %s |\n"
			  : "%-14s %13.6g %13.6g %10.3g %13.6g %11.3g %10.3g %5.0f%%  %s\n",
		       name, r->b0[j], bp, sp, r->b[j], r->se[j], r->moved[j], 100.0 * r->data_info[j], warn);
	}
	printf(md ? "\ncorrelation matrix of the estimates:\n\n" : "\ncorrelation matrix of the estimates:\n");
	for (size_t a = 0; a < r->nterm; a++) {
		printf(md ? "|" : " ");
		for (size_t b = 0; b < r->nterm; b++)
			printf(md ? " %.3f |" : " %7.3f", r->corr[a * r->nterm + b]);
		printf("\n");
		if (md && a == 0) {
			printf("|");
			for (size_t b = 0; b < r->nterm; b++)
				printf("---|");
			printf("\n");
		}
	}
	for (size_t k = 0; k < r->nrec; k++) {
		printf("\nrecord %s: RMS error before -> after\n", o->records[k]);
		for (int q = 0; q < PMM_RQ_COUNT; q++)
			if (!isnan(r->before[k][q].rms))
				printf("  %-18s %10.4g -> %-10.4g\n", qname[q], r->before[k][q].rms, r->after[k][q].rms);
	}
	size_t heavy = 0;
	for (size_t j = 0; j < r->nterm; j++)
		heavy += (r->flags[j] & (PMM_ID_PRIOR_HEAVY | PMM_ID_UNINFORMED)) != 0;
	if (r->ntrial) {
		printf("\ntrial measures (predicted before -> after, trial +- uncertainty):\n");
		for (size_t k = 0; k < r->ntrial; k++)
			printf("  line %ld %s %s: %.4g -> %.4g, trial %.4g +- %.3g %s\n", tr[k].trial->line,
			       pmm_sim_kind_name(tr[k].trial->kind), tr[k].trial->measure, r->trial_before[k],
			       r->trial_after[k], tr[k].trial->trial, tr[k].sd, tr[k].trial->unit);
	}
	if (o->id.prior && heavy)
		printf("\n%zu of %zu coefficients are carried mostly by the prior (the PMM fit): the observations "
		       "(%zu residuals) say little about them.\n", heavy, r->nterm, r->nresid);
}

/* The prior from the campaign fit: the fit's condition at the model
 * condition's (h/T, Fn), its chosen coefficients and full covariance. */
static int campaign_prior(const struct opts *o, const pmm_condition *mc, double *mean, double *cov)
{
	pmm_campaign *c = NULL;
	pmm_campaign_fit *f = NULL;
	int code = pmm_cli_fit_campaign("identify", o->campaign, o->procedure, 1, &c, &f);
	if (code)
		return code;
	size_t mi = 0, k = f->ncond;
	if (pmm_model_find(f->model, mc->h_T, mc->Fn, PMM_REGIME_AHEAD, 1e-6, &mi) == PMM_OK)
		for (k = 0; k < f->ncond && f->cond[k].model_index != mi; k++)
			;
	if (k == f->ncond) {
		fprintf(stderr, "pmm identify: %s: the campaign fit has no ahead condition at h/T %g, Fn %g (the "
			"model's condition): give the campaign the model came from\n", o->campaign, mc->h_T, mc->Fn);
		code = PMM_EXIT_USAGE;
	} else {
		pmm_error err = {0};
		int st = pmm_identify_prior_from_fit(f, k, &o->id, mean, cov, &err);
		if (st)
			code = st == PMM_ENOTFOUND ? (fprintf(stderr, "pmm identify: %s: %s\n", o->campaign, err.text),
						      PMM_EXIT_USAGE)
						   : pmm_cli_report("identify", st, &err);
	}
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	return code;
}

int cmd_identify(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_model *m = NULL;
	if ((st = pmm_cli_model_read("identify", o.model, &m)))
		return st;
	pmm_error err = {0};
	int code = PMM_EXIT_OK;
	pmm_record **rec = calloc((size_t)o.nrecords + 1, sizeof *rec);
	pmm_trials *trials = NULL;
	pmm_identify_trial *obs = NULL;
	size_t nobs = 0, cond = 0;
	double h_T = o.have_depth ? o.depth : NAN;
	for (int k = 0; !code && k < o.nrecords; k++) {
		if ((st = pmm_replay_record_read(o.records[k], &rec[k], &err)))
			code = pmm_cli_report("identify", st, &err);
		else if (isnan(h_T))
			h_T = rec[k]->h_T;
	}
	if (!code) {
		if (pmm_cli_ahead_condition(m, h_T, &cond)) {
			fprintf(stderr, "pmm identify: %s has no ahead condition at h/T %g\n", o.model, h_T);
			code = PMM_EXIT_USAGE;
		}
	}
	if (!code && o.trials) {
		if ((st = pmm_trials_read(o.trials, &trials, &err)))
			code = pmm_cli_report("identify", st, &err);
		obs = trials ? calloc(trials->n + 1, sizeof *obs) : NULL;
		for (size_t k = 0; !code && trials && k < trials->n; k++) {
			const pmm_trial *t = &trials->row[k];
			if (fabs(t->h_T - pmm_model_condition(m, cond)->h_T) > 1e-9 || isnan(t->trial))
				continue;
			if (!(t->sd > 0.0)) {
				fprintf(stderr, "pmm identify: %s:%ld: a trial used as an observation needs its "
					"`uncertainty` (the standard deviation of the trial value)\n", o.trials, t->line);
				code = PMM_EXIT_USAGE;
				break;
			}
			if (!t->side) {
				fprintf(stderr, "pmm identify: %s:%ld: an observation needs its side (the overshoots "
					"depend on it)\n", o.trials, t->line);
				code = PMM_EXIT_USAGE;
				break;
			}
			obs[nobs++] = (pmm_identify_trial){t, t->sd};
		}
	}
	double pmean[PMM_IDENTIFY_MAX_TERMS], pcov[PMM_IDENTIFY_MAX_TERMS * PMM_IDENTIFY_MAX_TERMS];
	if (!code && o.campaign && !(code = campaign_prior(&o, pmm_model_condition(m, cond), pmean, pcov))) {
		o.id.prior_mean = pmean;
		o.id.prior_cov = pcov;
	}
	pmm_identify_result r;
	memset(&r, 0, sizeof r);
	pmm_model *out = NULL;
	if (!code) {
		pmm_sim_config cfg;
		pmm_sim_config_default(&cfg);
		st = pmm_identify_run(m, cond, &cfg, (const pmm_record *const *)rec, (size_t)o.nrecords, obs, nobs, &o.id,
				      &r, o.output ? &out : NULL, &err);
		if (st)
			code = pmm_cli_report("identify", st, &err);
	}
	if (!code) {
		const char *lead = o.fmt == PMM_REPORT_MARKDOWN ? "" : "# ";
		char prior_text[4200];
		if (o.campaign)
			snprintf(prior_text, sizeof prior_text, "prior: the %s fit of campaign %s, its coefficients with their "
				 "full covariance (correlations included)",
				 pmm_campaign_fit_procedure_name(o.procedure), o.campaign);
		else
			snprintf(prior_text, sizeof prior_text, "%s", o.id.prior ? "prior: the model's values and std_error "
				 "(diagonal: the PMM fit's correlations not carried)" : "no prior");
		printf("%spmm %s identify: model %s, condition h/T %g; %d record(s), %zu trial measure(s); output error, "
		       "weighted by psi %.3g deg, r %.3g deg/s, u v %.3g m/s, position %.3g m; %s\n", lead, pmm_version(),
		       o.model, pmm_model_condition(m, cond)->h_T, o.nrecords, nobs, o.id.sd_psi * 180 / M_PI,
		       o.id.sd_r * 180 / M_PI, o.id.sd_uv, o.id.sd_xy,
		       prior_text);
		printf("%sJacobian by forward differences of whole replays (rtol %g): docs/identify.md says why\n", lead,
		       o.id.rtol);
		report(&o, &r, obs);
		if (r.near_singular)
			fprintf(stderr, "pmm identify: warning: the information matrix is near-singular (condition %.3g)\n",
				r.cond);
		if (out) {
			/* the whole model file, the condition's coefficients replaced */
			for (size_t j = 0; !code && j < r.nterm; j++) {
				const pmm_coef *c = pmm_model_find_coef(out, 0, o.id.eq[j], &o.id.term[j]);
				if (!c || pmm_model_set_coef(m, cond, o.id.eq[j], c))
					code = PMM_EXIT_FAIL;
			}
			if (!code)
				code = write_atomic(m, o.output);
		}
	}
	int wr = pmm_cli_flush_stdout();
	pmm_identify_result_free(&r);
	pmm_model_free(out);
	for (int k = 0; k < o.nrecords; k++)
		pmm_replay_record_free(rec[k]);
	free(rec);
	free(obs);
	pmm_trials_free(trials);
	pmm_model_free(m);
	return code ? code : wr;
}
