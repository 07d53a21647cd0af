/* pmm fit: least squares of one equation's terms on the PMM observations of
 * chosen modes, for each condition (h/T, Fn) of a campaign, with term
 * selection and a Table-2 significance report per condition. */
#include "commands.h"

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/design.h>
#include <pmm/report.h>
#include <pmm/select.h>
#include <pmm/structure.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm fit [OPTIONS] CAMPAIGN\n"
	"       pmm fit --all [OPTIONS] CAMPAIGN\n"
	"Fit the derivatives of one equation (X, Y or N) by least squares to the\n"
	"observations of the chosen test modes, per condition (h/T, Fn), select the\n"
	"terms, and print a Table-2 significance report for each condition.\n"
	"\n"
	"With --all: fit X, Y and N for every condition from all modes (eq. (5)),\n"
	"print the coefficient tables (the paper's Tables 3-5) and write the model\n"
	"file for pmm sim (docs/campaign-fit.md).\n"
	"\n"
	"Options:\n"
	"      --all             the whole campaign (no --equation/--mode needed)\n"
	"      --procedure P     --all: sequential (default: static modes, then the\n"
	"                        dynamic modes with the static terms held fixed) or\n"
	"                        joint (all modes in one stacked design, sparse QR)\n"
	"  -o, --output FILE     --all: write the model file (CSV, docs/model-file.md)\n"
	"      --show WHAT       --all: values (default), se or t under each value\n"
	"      --reports         --all: also the Table-2 report of every stage\n"
	"      --x-terms LIST, --y-terms LIST, --n-terms LIST\n"
	"                        --all: candidate terms per equation (default eq. (5))\n"
	"  -e, --equation EQ     X, Y or N (required without --all)\n"
	"  -m, --mode MODES      test modes, e.g. A or CDE (required without --all)\n"
	"  -t, --terms LIST      candidate terms, e.g. \"v vn v|v| v|v|n vnn vvv\"\n"
	"                        (default: the terms of eq. (5) the modes identify;\n"
	"                        docs/design-matrices.md)\n"
	"  -s, --select METHOD   none, backward (default; by t, the paper's method),\n"
	"                        forward, stepwise (partial F) or subsets\n"
	"  -c, --criterion C     subsets: adjr2, aic, bic (default), cp or press\n"
	"  -a, --alpha A         significance level for tT and FT (default 0.05)\n"
	"      --p-enter P       forward/stepwise: p-value to enter (default 0.05)\n"
	"      --p-remove P      stepwise: p-value to remove (default 0.10)\n"
	"      --hierarchy       no term without its lower-order parents\n"
	"      --no-parity       allow terms that break X even / Y, N odd\n"
	"      --force-in TERM   keep TERM in every model (repeatable)\n"
	"      --force-out TERM  never use TERM (repeatable)\n"
	"      --h-t H           only the condition with this h/T\n"
	"  -r, --rows KIND       dynamic modes: harmonic (default: mean, cos and sin\n"
	"                        components), rebuilt (time rows of the force rebuilt\n"
	"                        from its harmonics) or samples (every logged sample)\n"
	"  -k, --harmonics K     harmonics used in harmonic/rebuilt rows (default 1)\n"
	"  -f, --format FMT      text (default), markdown, csv or latex\n"
	"      --vif             a VIF row under each model\n"
	"  -j, --threads N       analyse N runs at once (default: the online cores);\n"
	"                        the results are the same for any N\n"
	"  -h, --help            this help\n"
	"\n"
	"Flagged runs (pmm harmonics) are left out and listed. Coefficients are shown\n"
	"x 1e5; statistics: STD (residual standard error), F and its critical FT, R,\n"
	"tT the critical two-sided t; R^2 and F are centred only with the constant\n"
	"term `0` among the terms (docs/statistics.md).\n"
	"\n"
	"Exit status: 0 ok, 1 a failed computation, 2 bad usage or bad input\n"
	"(including too few runs for the model and collinear terms with --select none).\n";

#define MAXTERMS 64
#define MAXCOND 64

struct opts {
	int eq;
	char modes[8];
	const char *terms;
	pmm_select_opts sel;
	pmm_report_opts rep;
	int rows;            /* 'h' harmonic, 'r' rebuilt, 's' samples */
	int K;
	double h_t;          /* NAN: all */
	char *force_in[MAXTERMS], *force_out[MAXTERMS];
	int nin, nout;
	int all, procedure, show, reports;
	int nthreads;
	const char *output;
	const char *eq_terms[3];
};

enum { OPT_PENTER = 256, OPT_PREMOVE, OPT_HIER, OPT_NOPARITY, OPT_FIN, OPT_FOUT, OPT_HT, OPT_VIF,
       OPT_ALL, OPT_PROC, OPT_SHOW, OPT_REPORTS, OPT_XT, OPT_YT, OPT_NT };

static int parse_equation(const char *s)
{
	if (!strcmp(s, "X"))
		return PMM_EQ_X;
	if (!strcmp(s, "Y"))
		return PMM_EQ_Y;
	if (!strcmp(s, "N"))
		return PMM_EQ_N;
	return -1;
}

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"equation", required_argument, NULL, 'e'}, {"mode", required_argument, NULL, 'm'},
		{"terms", required_argument, NULL, 't'},    {"select", required_argument, NULL, 's'},
		{"criterion", required_argument, NULL, 'c'}, {"alpha", required_argument, NULL, 'a'},
		{"p-enter", required_argument, NULL, OPT_PENTER},
		{"p-remove", required_argument, NULL, OPT_PREMOVE},
		{"hierarchy", no_argument, NULL, OPT_HIER}, {"no-parity", no_argument, NULL, OPT_NOPARITY},
		{"force-in", required_argument, NULL, OPT_FIN}, {"force-out", required_argument, NULL, OPT_FOUT},
		{"h-t", required_argument, NULL, OPT_HT},    {"rows", required_argument, NULL, 'r'},
		{"harmonics", required_argument, NULL, 'k'}, {"format", required_argument, NULL, 'f'},
		{"vif", no_argument, NULL, OPT_VIF},         {"help", no_argument, NULL, 'h'},
		{"all", no_argument, NULL, OPT_ALL},         {"procedure", required_argument, NULL, OPT_PROC},
		{"output", required_argument, NULL, 'o'},    {"show", required_argument, NULL, OPT_SHOW},
		{"reports", no_argument, NULL, OPT_REPORTS}, {"x-terms", required_argument, NULL, OPT_XT},
		{"y-terms", required_argument, NULL, OPT_YT}, {"n-terms", required_argument, NULL, OPT_NT},
		{"threads", required_argument, NULL, 'j'},  {NULL, 0, NULL, 0}};
	static const char *const methods[] = {"none", "backward", "forward", "stepwise", "subsets"};
	static const char *const crits[] = {"adjr2", "aic", "bic", "cp", "press"};
	int ch;
	long k;
	double v;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "e:m:t:s:c:a:r:k:f:o:j:h", longopts, NULL)) != -1) {
		switch (ch) {
		case OPT_ALL:
			o->all = 1;
			break;
		case OPT_PROC:
			if (!strcmp(optarg, "sequential"))
				o->procedure = PMM_FIT_SEQUENTIAL;
			else if (!strcmp(optarg, "joint"))
				o->procedure = PMM_FIT_JOINT;
			else
				return pmm_cli_usage_error("fit", "unknown procedure '%s' (sequential, joint)", optarg);
			break;
		case 'o':
			o->output = optarg;
			break;
		case OPT_SHOW:
			if (!strcmp(optarg, "values"))
				o->show = PMM_TABLE_VALUES;
			else if (!strcmp(optarg, "se"))
				o->show = PMM_TABLE_SE;
			else if (!strcmp(optarg, "t"))
				o->show = PMM_TABLE_T;
			else
				return pmm_cli_usage_error("fit", "unknown --show '%s' (values, se, t)", optarg);
			break;
		case OPT_REPORTS:
			o->reports = 1;
			break;
		case OPT_XT:
		case OPT_YT:
		case OPT_NT:
			o->eq_terms[ch - OPT_XT] = optarg;
			break;
		case 'e':
			if ((o->eq = parse_equation(optarg)) < 0)
				return pmm_cli_usage_error("fit", "unknown equation '%s' (X, Y or N)", optarg);
			break;
		case 'm':
			if (strlen(optarg) >= sizeof o->modes)
				return pmm_cli_usage_error("fit", "too many modes '%s'", optarg);
			for (const char *p = optarg; *p; p++)
				if (!pmm_mode_name(*p))
					return pmm_cli_usage_error("fit", "unknown mode '%c' in '%s' (A-F)", *p, optarg);
			snprintf(o->modes, sizeof o->modes, "%s", optarg);
			break;
		case 't':
			o->terms = optarg;
			break;
		case 's':
		case 'c': {
			const char *const *names = ch == 's' ? methods : crits;
			int found = -1;
			for (int i = 0; i < 5; i++)
				if (!strcmp(optarg, names[i]))
					found = i;
			if (found < 0)
				return pmm_cli_usage_error("fit", "unknown %s '%s'", ch == 's' ? "selection method" : "criterion", optarg);
			if (ch == 's')
				o->sel.method = (pmm_select_method)found;
			else
				o->sel.criterion = (pmm_select_criterion)found;
			break;
		}
		case 'a':
		case OPT_PENTER:
		case OPT_PREMOVE:
			if (pmm_cli_parse_double(optarg, &v) || !(v > 0 && v < 1))
				return pmm_cli_usage_error("fit", "expected a probability in (0, 1), found '%s'", optarg);
			if (ch == 'a')
				o->sel.alpha = v;
			else if (ch == OPT_PENTER)
				o->sel.p_enter = v;
			else
				o->sel.p_remove = v;
			break;
		case OPT_HIER:
			o->sel.hierarchy = 1;
			break;
		case OPT_NOPARITY:
			o->sel.parity = 0;
			break;
		case OPT_FIN:
		case OPT_FOUT:
			if (ch == OPT_FIN)
				o->force_in[o->nin++ % MAXTERMS] = optarg;
			else
				o->force_out[o->nout++ % MAXTERMS] = optarg;
			break;
		case OPT_HT:
			if (pmm_cli_parse_double(optarg, &o->h_t) || !(o->h_t > 1))
				return pmm_cli_usage_error("fit", "expected h/T > 1, found '%s'", optarg);
			break;
		case 'r':
			if (!strcmp(optarg, "harmonic") || !strcmp(optarg, "rebuilt") || !strcmp(optarg, "samples"))
				o->rows = optarg[0] == 'h' ? 'h' : optarg[0] == 'r' ? 'r' : 's';
			else
				return pmm_cli_usage_error("fit", "unknown row kind '%s' (harmonic, rebuilt, samples)", optarg);
			break;
		case 'k':
			if (pmm_cli_parse_int(optarg, 1, 8, &k))
				return pmm_cli_usage_error("fit", "expected a number of harmonics 1-8, found '%s'", optarg);
			o->K = (int)k;
			break;
		case 'f':
			if ((int)(o->rep.format = (pmm_report_format)pmm_report_format_parse(optarg)) < 0)
				return pmm_cli_usage_error("fit", "unknown format '%s' (text, markdown, csv, latex)", optarg);
			break;
		case OPT_VIF:
			o->rep.show_vif = 1;
			break;
		case 'j':
			if (pmm_cli_parse_threads("fit", optarg, &o->nthreads))
				return PMM_EXIT_USAGE;
			break;
		case 'h':
			fputs(usage_text, stdout);
			return -1;
		default:
			return pmm_cli_usage_error("fit", "bad option");
		}
	}
	if (o->nin > MAXTERMS || o->nout > MAXTERMS)
		return pmm_cli_usage_error("fit", "too many --force-in/--force-out terms");
	if (!o->all && o->eq < 0)
		return pmm_cli_usage_error("fit", "--equation X, Y or N is required (or --all)");
	if (!o->all && !o->modes[0])
		return pmm_cli_usage_error("fit", "--mode is required (e.g. --mode A), or --all");
	if (o->all && (o->eq >= 0 || o->modes[0] || o->terms))
		return pmm_cli_usage_error("fit", "--all fits every equation and mode: use --x-terms/--y-terms/--n-terms");
	if (optind != argc - 1)
		return pmm_cli_usage_error("fit", optind >= argc ? "missing CAMPAIGN file" : "expected one CAMPAIGN file");
	return 0;
}

/* The candidate terms: given, or the union of what the modes identify. */
static int candidate_terms(const struct opts *o, pmm_term *terms, size_t *p)
{
	pmm_error e;
	*p = 0;
	if (o->terms) {
		int st = pmm_terms_parse_list(o->terms, terms, MAXTERMS, p, &e);
		if (st != PMM_OK) {
			fprintf(stderr, "pmm fit: --terms, column %ld: %s\n", e.column, e.text);
			return PMM_EXIT_USAGE;
		}
	} else {
		for (const char *m = o->modes; *m; m++) {
			pmm_term t[MAXTERMS];
			size_t n;
			pmm_structure_terms(o->eq, *m, t, MAXTERMS, &n);
			for (size_t i = 0; i < n; i++) {
				int dup = 0;
				for (size_t j = 0; j < *p; j++)
					dup |= pmm_term_equal(&terms[j], &t[i]);
				if (!dup && *p < MAXTERMS)
					terms[(*p)++] = t[i];
			}
		}
	}
	if (*p == 0) {
		fprintf(stderr, "pmm fit: no candidate terms for equation %c in mode(s) %s\n",
			"XYN"[o->eq], o->modes);
		return PMM_EXIT_USAGE;
	}
	return 0;
}

static int term_index(const pmm_term *terms, size_t p, const char *s, const char *what)
{
	pmm_term t;
	pmm_error e;
	if (pmm_term_parse(s, &t, &e) != PMM_OK) {
		fprintf(stderr, "pmm fit: %s '%s', column %ld: %s\n", what, s, e.column, e.text);
		return -2;
	}
	for (size_t j = 0; j < p; j++)
		if (pmm_term_equal(&terms[j], &t))
			return (int)j;
	fprintf(stderr, "pmm fit: %s '%s' is not among the candidate terms\n", what, s);
	return -2;
}

struct condition {
	double h_t, fn;
};

static int same_condition(const pmm_run_result *r, const struct condition *c)
{
	return pmm_run_in_condition(r, c->h_t, c->fn);
}

static int add_rows(pmm_design *d, const pmm_campaign *c, const pmm_run_result *res, int i,
		    const struct opts *o, pmm_error *err)
{
	const pmm_run_result *r = &res[i];
	if (!pmm_mode_is_dynamic(r->mode))
		return pmm_design_add_steady(d, r, i);
	if (o->rows == 'h')
		return pmm_design_add_harmonic(d, r, i, o->K, 1);
	if (o->rows == 'r')
		return pmm_design_add_rebuilt(d, r, i, o->K, 32);
	pmm_run_result again;
	const pmm_run *run = pmm_campaign_find_run(c, r->id);
	return pmm_design_add_samples(d, c, run, i, &again, err);
}

static int fit_condition(const pmm_campaign *c, const pmm_run_result *res, size_t nres,
			 const struct condition *cond, const pmm_term *terms, size_t p,
			 const struct opts *o)
{
	pmm_design *d = pmm_design_alloc(o->eq, terms, p);
	if (!d)
		return PMM_EXIT_FAIL;
	pmm_error err;
	int st = PMM_OK;
	size_t nruns = 0;
	for (size_t i = 0; i < nres && st == PMM_OK; i++) {
		if (!same_condition(&res[i], cond) || !strchr(o->modes, res[i].mode) || res[i].flags)
			continue;
		st = add_rows(d, c, res, (int)i, o, &err);
		nruns++;
	}
	if (st != PMM_OK) {
		pmm_design_free(d);
		return pmm_cli_report("fit", st, &err);
	}
	unsigned char fin[MAXTERMS] = {0}, fout[MAXTERMS] = {0};
	for (int i = 0; i < o->nin; i++) {
		int j = term_index(terms, p, o->force_in[i], "--force-in");
		if (j < 0) {
			pmm_design_free(d);
			return PMM_EXIT_USAGE;
		}
		fin[j] = 1;
	}
	for (int i = 0; i < o->nout; i++) {
		int j = term_index(terms, p, o->force_out[i], "--force-out");
		if (j < 0) {
			pmm_design_free(d);
			return PMM_EXIT_USAGE;
		}
		fout[j] = 1;
	}
	pmm_select_opts so = o->sel;
	so.force_in = fin;
	so.force_out = fout;
	so.intercept_col = pmm_design_intercept(d);
	char title[200], note[400];
	snprintf(title, sizeof title, "Table 2: equation %c, mode %s, h/T %g, Fn %.4f: %zu runs, %zu rows",
		 "XYN"[o->eq], o->modes, cond->h_t, cond->fn, nruns, d->n);
	snprintf(note, sizeof note,
		 "pmm %s fit; prime system (SNAME); rows: %s; alpha %g; R^2 %s", pmm_version(),
		 o->rows == 'h' ? "steady means and harmonic components" : o->rows == 'r' ? "rebuilt time rows" : "logged samples",
		 so.alpha, so.intercept_col >= 0 ? "centred (constant term present)" : "uncentred (no constant term)");
	pmm_select_result *sel = NULL;
	if (d->n <= p && so.method == PMM_SELECT_NONE) {
		fprintf(stderr, "pmm fit: %s: %zu observation rows from %zu runs for %zu terms: too few runs "
				"for the model (need more rows than terms)\n", title, d->n, nruns, p);
		pmm_design_free(d);
		return PMM_EXIT_USAGE;
	}
	st = pmm_select(d, &so, &sel, &err);
	int code = PMM_EXIT_OK;
	if (sel) {
		pmm_report_opts ro = o->rep;
		ro.title = title;
		ro.note = note;
		if (pmm_report_table2(stdout, d, sel, &ro) != PMM_OK)
			code = PMM_EXIT_FAIL;
		printf("\n");
	}
	if (st == PMM_ESINGULAR && sel && sel->nstep > 0) {
		char buf[512];
		pmm_regress_aliased_text(sel->step[0].fit, buf, sizeof buf);
		fprintf(stderr, "pmm fit: %s: collinear terms: %s\n", title, buf);
		code = PMM_EXIT_USAGE;
	} else if (st != PMM_OK) {
		code = pmm_cli_report("fit", st, &err);
	}
	pmm_select_result_free(sel);
	pmm_design_free(d);
	return code;
}

/* A condition whose runs all have the propeller astern (eta < 0): X on its
 * candidates in eta alone, as pmm fit --all fits the astern block; other
 * equations, and forced terms that are not in eta alone, do not apply. */
static int fit_astern(const pmm_campaign *c, const pmm_run_result *res, size_t nres,
		      const struct condition *cond, const pmm_term *terms, size_t p, const struct opts *o)
{
	pmm_term aterms[MAXTERMS];
	size_t na = 0;
	for (size_t j = 0; o->eq == PMM_EQ_X && j < p; j++)
		if (pmm_structure_astern_term(&terms[j]))
			aterms[na++] = terms[j];
	if (na == 0) {
		if (o->eq == PMM_EQ_X)
			fprintf(stderr, "pmm fit: condition h/T %g Fn %.4f left out: its runs have the propeller "
					"astern (eta < 0), which identify X in eta alone, and no candidate term is "
					"(add 0 n nn to --terms to fit its astern block)\n", cond->h_t, cond->fn);
		else
			fprintf(stderr, "pmm fit: condition h/T %g Fn %.4f left out: its runs have the propeller "
					"astern (eta < 0), which identify X in eta alone (X'0, X'eta, X'eta eta) "
					"and nothing of %c\n", cond->h_t, cond->fn, "XYN"[o->eq]);
		return PMM_EXIT_OK;
	}
	struct opts ao = *o;
	ao.nin = ao.nout = 0;
	for (int pass = 0; pass < 2; pass++) {
		char *const *list = pass ? o->force_out : o->force_in;
		int n = pass ? o->nout : o->nin;
		for (int i = 0; i < n; i++) {
			pmm_term t;
			int found = 0;
			if (pmm_term_parse(list[i], &t, NULL) == PMM_OK)
				for (size_t j = 0; j < na; j++)
					found |= pmm_term_equal(&aterms[j], &t);
			if (found && pass)
				ao.force_out[ao.nout++] = list[i];
			else if (found)
				ao.force_in[ao.nin++] = list[i];
			else
				fprintf(stderr, "pmm fit: condition h/T %g Fn %.4f (propeller astern): --force-%s "
						"'%s' does not apply (not a candidate in eta alone)\n",
					cond->h_t, cond->fn, pass ? "out" : "in", list[i]);
		}
	}
	return fit_condition(c, res, nres, cond, aterms, na, &ao);
}

/* --all: the whole campaign, Tables 3-5 and the model file. */
static int fit_all(const pmm_campaign *c, const struct opts *o)
{
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_defaults(&fo);
	fo.procedure = o->procedure;
	fo.nthreads = o->nthreads;
	fo.sel = o->sel;
	pmm_term terms[3][MAXTERMS];
	for (int eq = 0; eq < 3; eq++) {
		if (!o->eq_terms[eq])
			continue;
		pmm_error e;
		size_t n;
		if (pmm_terms_parse_list(o->eq_terms[eq], terms[eq], MAXTERMS, &n, &e) != PMM_OK) {
			fprintf(stderr, "pmm fit: --%c-terms, column %ld: %s\n", "xyn"[eq], e.column, e.text);
			return PMM_EXIT_USAGE;
		}
		fo.terms[eq] = terms[eq];
		fo.nterms[eq] = n;
	}
	pmm_error err;
	pmm_campaign_fit *f = NULL;
	int st = pmm_campaign_fit_run(c, &fo, &f, &err);
	if (st != PMM_OK)
		return pmm_cli_report("fit", st, &err);
	char note[300];
	snprintf(note, sizeof note, "pmm %s fit --all, %s procedure, selection %s; campaign '%s'", pmm_version(),
		 o->procedure == PMM_FIT_JOINT ? "joint" : "sequential",
		 (const char *[]){"none", "backward", "forward", "stepwise", "subsets"}[o->sel.method], c->name);
	pmm_report_opts ro = o->rep;
	ro.note = note;
	for (size_t i = 0; i < f->nleft; i++) {
		char flags[128];
		fprintf(stderr, "pmm fit: run '%s' left out: flagged %s by the harmonic analysis\n", f->left[i].id,
			pmm_flags_text(f->left[i].flags, flags, sizeof flags));
	}
	int code = PMM_EXIT_OK;
	for (int eq = 0; eq < 3 && code == PMM_EXIT_OK; eq++) {
		if (pmm_report_coefficients(stdout, f->model, eq, o->show, &ro) != PMM_OK)
			code = PMM_EXIT_FAIL;
		printf("\n");
	}
	for (size_t k = 0; k < f->ncond; k++)
		if (f->cond[k].note[0])
			fprintf(stderr, "pmm fit: %s\n", f->cond[k].note);
	if (f->nleft) {
		printf("%sleft out (flagged by the harmonic analysis):", o->rep.format == PMM_REPORT_CSV ? "# " : "");
		for (size_t i = 0; i < f->nleft; i++)
			printf(" %s", f->left[i].id);
		printf("\n\n");
	}
	for (size_t k = 0; o->reports && k < f->ncond && code == PMM_EXIT_OK; k++)
		for (int eq = 0; eq < 3; eq++)
			for (int s = 0; s < f->cond[k].nstage[eq]; s++) {
				const pmm_fit_stage *sg = &f->cond[k].stage[eq][s];
				char title[200];
				snprintf(title, sizeof title, "Table 2: equation %c, %s stage, h/T %g, Fn %.4f, %zu rows",
					 "XYN"[eq], sg->name, f->cond[k].h_t, f->cond[k].fn, sg->design->n);
				pmm_report_opts r2 = o->rep;
				r2.title = title;
				if (pmm_report_table2(stdout, sg->design, sg->sel, &r2) != PMM_OK)
					code = PMM_EXIT_FAIL;
				printf("\n");
			}
	if (code == PMM_EXIT_OK && o->output) {
		/* written under a temporary name and renamed, so that a half-written
		 * model never looks finished */
		char tmp[PMM_PATH_MAX + 16];
		snprintf(tmp, sizeof tmp, "%s.tmp", o->output);
		st = pmm_model_write(f->model, tmp, &err);
		if (st == PMM_OK && rename(tmp, o->output) != 0)
			st = pmm_error_set(&err, PMM_EIO, o->output, 0, 0, "cannot rename %s into place", tmp);
		if (st != PMM_OK) {
			remove(tmp);
			code = pmm_cli_report("fit", st, &err);
			if (st == PMM_EIO)  /* the campaign was good: a failed write */
				code = PMM_EXIT_FAIL;
		} else {
			fprintf(stderr, "pmm fit: model written to %s (%zu conditions)\n", o->output, pmm_model_condition_count(f->model));
		}
	}
	pmm_campaign_fit_free(f);
	return code;
}

int cmd_fit(int argc, char **argv)
{
	struct opts o = {.eq = -1, .rows = 'h', .K = 1, .h_t = NAN, .nthreads = pmm_online_cores()};
	pmm_select_defaults(&o.sel);
	pmm_report_defaults(&o.rep);
	int st = parse_args(argc, argv, &o);
	if (st != 0)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_term terms[MAXTERMS];
	size_t p = 0;
	if (!o.all && (st = candidate_terms(&o, terms, &p)) != 0)
		return st;
	pmm_error err;
	pmm_campaign *c;
	st = pmm_campaign_read(argv[optind], &c, &err);
	if (st != PMM_OK)
		return pmm_cli_report("fit", st, &err);
	if (o.all) {
		int code = fit_all(c, &o);
		int wr = pmm_cli_flush_stdout();
		pmm_campaign_free(c);
		return code ? code : wr;
	}
	size_t nrun = c->nrun ? c->nrun : 1;
	pmm_run_result *res = calloc(nrun, sizeof *res);
	unsigned char *want = calloc(nrun, 1);
	struct condition cond[MAXCOND];
	size_t nres = 0, ncond = 0;
	int code = res && want ? PMM_EXIT_OK : PMM_EXIT_FAIL;
	for (size_t i = 0; code == PMM_EXIT_OK && i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		want[i] = strchr(o.modes, r->mode) && (isnan(o.h_t) || fabs(r->h_t - o.h_t) <= 0.005);
	}
	if (code == PMM_EXIT_OK) {
		pmm_run_batch b = {.want = want, .nthreads = o.nthreads, .res = res};
		if ((st = pmm_analyse_runs(c, &b, &err)) != PMM_OK)
			code = pmm_cli_report("fit", st, &err);
	}
	for (size_t i = 0; code == PMM_EXIT_OK && i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		if (!want[i])
			continue;
		if (nres < i)
			res[nres] = res[i];
		if (res[nres].flags) {
			char f[128];
			fprintf(stderr, "pmm fit: run '%s' left out: flagged %s by the harmonic analysis\n",
				r->id, pmm_flags_text(res[nres].flags, f, sizeof f));
		}
		struct condition here = {0};
		pmm_run_condition(&res[nres], &here.h_t, &here.fn);
		size_t k = 0;
		while (k < ncond && !same_condition(&res[nres], &cond[k]))
			k++;
		if (k == ncond && ncond < MAXCOND)
			cond[ncond++] = here;
		nres++;
	}
	if (code == PMM_EXIT_OK && ncond == 0) {
		fprintf(stderr, "pmm fit: no runs of mode(s) %s%s in %s\n", o.modes,
			isnan(o.h_t) ? "" : " at that h/T", c->path);
		code = PMM_EXIT_USAGE;
	}
	for (size_t k = 0; k < ncond && code == PMM_EXIT_OK; k++) {
		if (pmm_run_condition_regime(res, nres, cond[k].h_t, cond[k].fn) == PMM_REGIME_AHEAD)
			code = fit_condition(c, res, nres, &cond[k], terms, p, &o);
		else
			code = fit_astern(c, res, nres, &cond[k], terms, p, &o);
	}
	int wr = pmm_cli_flush_stdout();
	free(res);
	free(want);
	pmm_campaign_free(c);
	return code ? code : wr;
}
