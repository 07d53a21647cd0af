/* pmm fit: least squares of one equation's terms on the PMM observations of
 * chosen modes, for each condition (h/T, Fn) of a campaign, with term
 * selection and a Table-2 significance report per condition. */
#include "commands.h"
#include "fit_repeats.h"

#include <pmm/condition.h>
#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/design.h>
#include <pmm/report.h>
#include <pmm/select.h>
#include <pmm/structure.h>
#include <pmm/version.h>

#include <errno.h>
#include <getopt.h>
#include <sys/stat.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm fit [OPTIONS] CAMPAIGN\n"
	"       pmm fit --all [OPTIONS] CAMPAIGN\n"
	"       pmm fit --table FILE --response COLUMN --terms LIST [OPTIONS]\n"
	"Fit the derivatives of one equation (X, Y or N) by least squares to the\n"
	"observations of the chosen test modes, per condition (h/T, Fn), select the\n"
	"terms, and print a Table-2 significance report for each condition.\n"
	"\n"
	"With --all: fit X, Y and N for every condition from all modes (eq. (5)),\n"
	"print the coefficient tables (the paper's Tables 3-5) and write the model\n"
	"file for pmm sim (docs/campaign-fit.md). The conditions it formed are\n"
	"printed first on stderr (runs per mode; speed, eta, drift, rudder and r'\n"
	"ranges).\n"
	"\n"
	"Conditions: the campaign's [condition NAME] sections, else the runs grouped\n"
	"by depth and nominal speed ([conditions] group_tolerance, 1 %); a run whose\n"
	"measured speed is off its nominal by more than speed_tolerance (2 %) is\n"
	"refused (docs/campaign-format.md). A condition or equation with no more rows\n"
	"than candidate terms is left out with a note saying what it lacks, and the\n"
	"rest is fitted.\n"
	"\n"
	"With --table: the same fit, selection and reports on any CSV of named\n"
	"columns (a steady-force table, a textbook data set, the rows written by\n"
	"--write-rows); the terms are column names, their products joined by '*'\n"
	"(\"x1 x2 x1*x2\") and the constant 0.\n"
	"\n"
	"Options:\n"
	"      --all             the whole campaign (no --equation/--mode needed)\n"
	"      --procedure P     --all: sequential (default: static modes, then the\n"
	"                        dynamic modes with the static terms held fixed) or\n"
	"                        joint (all modes in one stacked design, sparse QR)\n"
	"  -o, --output FILE     --all: write the model file (CSV, docs/model-file.md);\n"
	"                        a directory (existing, or a name ending in /): the\n"
	"                        model file and one CSV per table in it (model.csv,\n"
	"                        coefficients-X.csv, -Y, -N, stages.csv, left-out.csv,\n"
	"                        provenance.txt; docs/outputs.md)\n"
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
	"      --h-t H           only the conditions with this h/T\n"
	"      --condition C     only one condition: a [condition NAME] of the campaign,\n"
	"                        or its key h/T,Fn as printed (1.5,0.0655)\n"
	"  -r, --rows KIND       dynamic modes: harmonic (default: mean, cos and sin\n"
	"                        components), rebuilt (time rows of the force rebuilt\n"
	"                        from its harmonics) or samples (every logged sample)\n"
	"  -k, --harmonics K     harmonics used in harmonic/rebuilt rows (default 1; a\n"
	"                        run analysed with fewer gives the ones it has)\n"
	"      --write-rows FILE every row the fits used (CSV): run, mode, kind of row,\n"
	"                        the terms' columns, response, weight, fitted value,\n"
	"                        residual, leverage, studentized residual, Cook's\n"
	"                        distance (pmm plot rows draws them)\n"
	"      --table FILE      fit a CSV table of named columns instead of a campaign\n"
	"      --response COLUMN --table: the response column\n"
	"  -f, --format FMT      text (default), markdown, csv or latex; csv is one tidy\n"
	"                        table of plain values, one row per model and term,\n"
	"                        with standard errors and p-values (docs/outputs.md)\n"
	"      --vif             a VIF row under each model\n"
	"  -j, --threads N       analyse N runs at once (default: the online cores);\n"
	"                        the results are the same for any N\n"
	"  -h, --help            this help\n"
	"\n"
	"Flagged runs (pmm harmonics) are left out and listed. A term and its eta-\n"
	"child (v and vn, 0 and n ...) whose eta does not vary over the runs that\n"
	"determine them are one column: the child is left out, the parent includes it,\n"
	"and every output says so (docs/selection.md). Coefficients are shown\n"
	"x 1e5 (text, Markdown, LaTeX; CSV holds plain values); statistics: STD (residual standard error), F and its critical FT, R,\n"
	"tT the critical two-sided t; R^2 and F are centred only with the constant\n"
	"term `0` among the terms (docs/statistics.md).\n"
	"\n"
	"Exit status: 0 ok, 1 a failed computation, 2 bad usage or bad input\n"
	"(collinear terms with --select none; no condition with enough runs for the\n"
	"model).\n";

#define MAXTERMS 64
#define MAXCOND 64

struct opts {
	int eq;
	char modes[8];
	const char *terms;
	pmm_select_opts sel;
	pmm_report_opts rep;
	pmm_rows_kind rows;  /* --rows */
	int K;
	double h_T;          /* NAN: all */
	const char *condition; /* --condition NAME or h/T,Fn: only that one */
	char *force_in[MAXTERMS], *force_out[MAXTERMS];
	int nin, nout;
	int all, procedure, show, reports;
	int nthreads;
	const char *output;
	const char *eq_terms[3];
	const char *write_rows, *table, *response;
	/* outputs shared by every condition's fit (one table each) */
	int *csv_started;       /* the stdout CSV's header is written */
	FILE *rows_out;         /* --write-rows, or NULL */
	int *rows_started;      /* its header is written */
	const char *const *rows_cols; /* its term columns (the candidates' names) */
	size_t nrows_cols;
};

enum { OPT_PENTER = 256, OPT_PREMOVE, OPT_HIER, OPT_NOPARITY, OPT_FIN, OPT_FOUT, OPT_HT, OPT_VIF,
       OPT_ALL, OPT_PROC, OPT_SHOW, OPT_REPORTS, OPT_XT, OPT_YT, OPT_NT, OPT_WROWS, OPT_TABLE,
       OPT_RESPONSE, OPT_COND };

/* The option parts return 0 (taken), NOT_MINE (another part's), -1 (help
 * printed) or an exit code. */
#define NOT_MINE (-2)

/* Term selection: --select, --criterion, --alpha, --p-enter, --p-remove,
 * --hierarchy, --no-parity, --force-in, --force-out. */
static int selection_option(int ch, struct opts *o)
{
	double v;
	switch (ch) {
	case 's':
	case 'c': {
		int found = ch == 's' ? pmm_select_method_parse(optarg) : pmm_select_criterion_parse(optarg);
		if (found < 0)
			return pmm_cli_usage_error("fit", "unknown %s '%s'", ch == 's' ? "selection method" : "criterion", optarg);
		if (ch == 's')
			o->sel.method = (pmm_select_method)found;
		else
			o->sel.criterion = (pmm_select_criterion)found;
		return 0;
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
		return 0;
	case OPT_HIER:
		o->sel.hierarchy = 1;
		return 0;
	case OPT_NOPARITY:
		o->sel.parity = 0;
		return 0;
	case OPT_FIN:
		o->force_in[o->nin++ % MAXTERMS] = optarg;
		return 0;
	case OPT_FOUT:
		o->force_out[o->nout++ % MAXTERMS] = optarg;
		return 0;
	}
	return NOT_MINE;
}

/* The whole campaign: --all, --procedure, --output, --show, --reports,
 * --x-terms, --y-terms, --n-terms. */
static int all_option(int ch, struct opts *o)
{
	switch (ch) {
	case OPT_ALL:
		o->all = 1;
		return 0;
	case OPT_PROC:
		return pmm_cli_parse_procedure("fit", optarg, &o->procedure) ? PMM_EXIT_USAGE : 0;
	case 'o':
		o->output = optarg;
		return 0;
	case OPT_SHOW:
		if ((o->show = pmm_report_show_parse(optarg)) < 0)
			return pmm_cli_usage_error("fit", "unknown --show '%s' (values, se, t)", optarg);
		return 0;
	case OPT_REPORTS:
		o->reports = 1;
		return 0;
	case OPT_XT:
	case OPT_YT:
	case OPT_NT:
		o->eq_terms[ch - OPT_XT] = optarg;
		return 0;
	}
	return NOT_MINE;
}

/* One equation's fit, and what both fits share: --equation, --mode,
 * --terms, --h-t, --condition, --rows, --harmonics, --write-rows. */
static int equation_option(int ch, struct opts *o)
{
	long k;
	switch (ch) {
	case 'e':
		if ((o->eq = pmm_term_eq_parse(optarg)) < 0)
			return pmm_cli_usage_error("fit", "unknown equation '%s' (X, Y or N)", optarg);
		return 0;
	case 'm':
		if (strlen(optarg) >= sizeof o->modes)
			return pmm_cli_usage_error("fit", "too many modes '%s'", optarg);
		for (const char *p = optarg; *p; p++)
			if (!pmm_mode_name(*p))
				return pmm_cli_usage_error("fit", "unknown mode '%c' in '%s' (A-H)", *p, optarg);
		snprintf(o->modes, sizeof o->modes, "%s", optarg);
		return 0;
	case 't':
		o->terms = optarg;
		return 0;
	case OPT_HT:
		if (pmm_cli_parse_double(optarg, &o->h_T) || !(o->h_T > 1))
			return pmm_cli_usage_error("fit", "expected h/T > 1, found '%s'", optarg);
		return 0;
	case OPT_COND:
		o->condition = optarg;
		return 0;
	case 'r': {
		int kind = pmm_design_rows_kind_parse(optarg);
		if (kind < 0)
			return pmm_cli_usage_error("fit", "unknown row kind '%s' (harmonic, rebuilt, samples)", optarg);
		o->rows = (pmm_rows_kind)kind;
		return 0;
	}
	case 'k':
		if (pmm_cli_parse_int(optarg, 1, 8, &k))
			return pmm_cli_usage_error("fit", "expected a number of harmonics 1-8, found '%s'", optarg);
		o->K = (int)k;
		return 0;
	case OPT_WROWS:
		o->write_rows = optarg;
		return 0;
	}
	return NOT_MINE;
}

/* Input and output: --table, --response, --format, --vif, --threads, --help. */
static int io_option(int ch, struct opts *o)
{
	switch (ch) {
	case OPT_TABLE:
		o->table = optarg;
		return 0;
	case OPT_RESPONSE:
		o->response = optarg;
		return 0;
	case 'f':
		if (pmm_cli_parse_format("fit", optarg, PMM_CLI_FORMATS_ALL, &o->rep.format))
			return PMM_EXIT_USAGE;
		return 0;
	case OPT_VIF:
		o->rep.show_vif = 1;
		return 0;
	case 'j':
		return pmm_cli_parse_threads("fit", optarg, &o->nthreads) ? PMM_EXIT_USAGE : 0;
	case 'h':
		fputs(usage_text, stdout);
		return -1;
	}
	return NOT_MINE;
}

/* --table: the options that apply to a table fit. */
static int check_table_args(int argc, struct opts *o)
{
	if (o->all || o->eq >= 0 || o->modes[0] || !isnan(o->h_T) || o->output || o->condition)
		return pmm_cli_usage_error("fit", "--table fits one table: --all, --equation, --mode, --h-t, "
						  "--condition and --output do not apply");
	if (!o->response || !o->terms)
		return pmm_cli_usage_error("fit", "--table needs --response COLUMN and --terms LIST");
	if (o->sel.hierarchy)
		return pmm_cli_usage_error("fit", "--hierarchy needs terms of the term algebra, not "
						  "table columns");
	if (optind != argc)
		return pmm_cli_usage_error("fit", "--table FILE takes no CAMPAIGN");
	o->sel.parity = 0;  /* columns have no parity */
	return 0;
}

/* A campaign: one equation (--equation, --mode) or --all, and one file. */
static int check_campaign_args(int argc, const struct opts *o)
{
	if (o->response)
		return pmm_cli_usage_error("fit", "--response goes with --table");
	if (o->all && o->write_rows)
		return pmm_cli_usage_error("fit", "--write-rows goes with a single-equation fit (--all: "
						  "-o DIR writes every stage's table)");
	if (o->condition && !isnan(o->h_T))
		return pmm_cli_usage_error("fit", "--condition and --h-t both select conditions: give one");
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
		{"threads", required_argument, NULL, 'j'},  {"write-rows", required_argument, NULL, OPT_WROWS},
		{"table", required_argument, NULL, OPT_TABLE}, {"response", required_argument, NULL, OPT_RESPONSE},
		{"condition", required_argument, NULL, OPT_COND},
		{NULL, 0, NULL, 0}};
	int (*const parts[])(int, struct opts *) = {selection_option, all_option, equation_option, io_option};
	int ch;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "e:m:t:s:c:a:r:k:f:o:j:h", longopts, NULL)) != -1) {
		int st = NOT_MINE;
		for (size_t i = 0; st == NOT_MINE && i < sizeof parts / sizeof *parts; i++)
			st = parts[i](ch, o);
		if (st == NOT_MINE)
			return pmm_cli_usage_error("fit", "bad option");
		if (st != 0)
			return st;
	}
	if (o->nin > MAXTERMS || o->nout > MAXTERMS)
		return pmm_cli_usage_error("fit", "too many --force-in/--force-out terms");
	return o->table ? check_table_args(argc, o) : check_campaign_args(argc, o);
}

/* The candidate terms: given, or the union of what the modes identify. */
static int candidate_terms(const struct opts *o, pmm_term *terms, size_t *p)
{
	pmm_error e = {0};
	*p = 0;
	if (o->terms) {
		int st = pmm_structure_parse_terms(o->terms, terms, MAXTERMS, p, &e);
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

/* The column of a --force-in/--force-out term: a term of the term algebra,
 * or for a table design a column name of its terms. */
static int term_index(const pmm_design *d, const char *s, const char *what)
{
	pmm_term t;
	pmm_error e = {0};
	if (!d->named && pmm_term_parse(s, &t, &e) != PMM_OK) {
		fprintf(stderr, "pmm fit: %s '%s', column %ld: %s\n", what, s, e.column, e.text);
		return -2;
	}
	for (size_t j = 0; j < d->p; j++)
		if (d->named ? !strcmp(d->name[j], s) : pmm_term_equal(&d->term[j], &t))
			return (int)j;
	fprintf(stderr, "pmm fit: %s '%s' is not among the candidate terms\n", what, s);
	return -2;
}

struct condition {
	double h_T, Fn;
	char label[PMM_NAME_MAX + 40]; /* pmm_campaign_condition_label */
	const pmm_campaign *c;
};

/* A stage or condition whose rows do not outnumber its terms: left out
 * with a note, the other conditions fitted. */
#define LEFT_OUT 100

/* --condition NAME or h/T,Fn: the key of the campaign's condition it
 * names; 0, or PMM_EXIT_USAGE with the campaign's conditions listed. */
static int resolve_condition(const pmm_campaign *c, const char *arg, double *h_T, double *fn)
{
	const char *comma = strchr(arg, ',');
	const pmm_test_condition *t = NULL;
	if (comma) {
		char a[64];
		double h, f;
		snprintf(a, sizeof a, "%.*s", (int)(comma - arg < 63 ? comma - arg : 63), arg);
		if (pmm_cli_parse_double(a, &h) || pmm_cli_parse_double(comma + 1, &f))
			return pmm_cli_usage_error("fit", "--condition '%s': expected a name or h/T,Fn (e.g. 1.5,0.0655)",
						   arg);
		t = pmm_campaign_condition_find(c, round(h * 100) / 100, round(f * 1e4) / 1e4);
	} else {
		for (size_t k = 0; !t && k < c->ncond; k++)
			if (!strcmp(c->cond[k].name, arg))
				t = &c->cond[k];
	}
	if (t && t->nrun) {
		*h_T = round(t->h_T * 100) / 100;
		*fn = t->Fn;
		return 0;
	}
	fprintf(stderr, "pmm fit: --condition '%s': no such condition with runs in %s; its conditions:", arg,
		c->path);
	for (size_t k = 0; k < c->ncond; k++) {
		char l[200];
		if (c->cond[k].nrun)
			fprintf(stderr, "%s %s", k ? ";" : "",
				pmm_campaign_condition_label(c, round(c->cond[k].h_T * 100) / 100, c->cond[k].Fn, l, sizeof l));
	}
	fprintf(stderr, " (a name, or h/T,Fn as printed)\n");
	return PMM_EXIT_USAGE;
}

static int same_condition(const pmm_run_result *r, const struct condition *c)
{
	return pmm_condition_has_run(r, c->h_T, c->Fn);
}

/* One design to select and report: what its report and notes say of it,
 * and where its rows' repeat runs are. */
struct fit_job {
	const pmm_design *d;
	const char *title;      /* the report's title, before every message */
	const char *note_rows;  /* what its rows are, for the report's note */
	const char *key_names, *key_values; /* the leading CSV columns, or NULL */
	const char *lacks;      /* what the condition lacks, after a too-few-rows note, or NULL */
	/* the repeat marks: the results res[0..nres) of campaign c and each
	 * row's repeat label; label NULL: no repeats (c and res may be NULL) */
	const pmm_campaign *c;
	const pmm_run_result *res;
	size_t nres;
	const size_t *label;
};

/* The selection options of job j's design: o's, with its forced terms
 * (fin, fout: one flag a column). 0, or PMM_EXIT_USAGE after the message. */
static int job_selection(const struct fit_job *j, const struct opts *o, unsigned char *fin, unsigned char *fout,
			 pmm_select_opts *so)
{
	for (int pass = 0; pass < 2; pass++)
		for (int i = 0; i < (pass ? o->nout : o->nin); i++) {
			int col = term_index(j->d, pass ? o->force_out[i] : o->force_in[i],
					     pass ? "--force-out" : "--force-in");
			if (col < 0)
				return PMM_EXIT_USAGE;
			(pass ? fout : fin)[col] = 1;
		}
	*so = o->sel;
	so->force_in = fin;
	so->force_out = fout;
	so->intercept_col = pmm_design_intercept(j->d);
	return 0;
}

/* Prints the report of job j's selection sel (with its repeat runs' pure
 * error pe when it has them) and writes its rows with --write-rows. Returns
 * the exit code. */
static int job_report(const struct fit_job *j, const pmm_select_result *sel, const pmm_pure_error *pe,
		      const char *note, const struct opts *o)
{
	const pmm_design *d = j->d;
	int code = PMM_EXIT_OK;
	pmm_report_opts ro = o->rep;
	ro.title = j->title;
	ro.note = note;
	ro.key_names = j->key_names;
	ro.key_values = j->key_values;
	ro.no_header = *o->csv_started;
	if (pmm_report_table2(stdout, d, sel, &ro) != PMM_OK)
		code = PMM_EXIT_FAIL;
	if (ro.format == PMM_REPORT_CSV)
		*o->csv_started = 1;
	else
		printf("\n");
	if (j->label && pe->dof > 0) {  /* CSV: on stderr, so that stdout stays one table */
		FILE *to = ro.format == PMM_REPORT_CSV ? stderr : stdout;
		const int md = ro.format == PMM_REPORT_MARKDOWN;
		char what[240];
		if (pmm_fit_print_repeats(to, j->c, j->res, j->nres, j->label, md, "the rows of the report above") !=
		    PMM_OK)
			code = PMM_EXIT_FAIL;
		snprintf(what, sizeof what, "equation %c", "XYN"[d->eq]);
		pmm_fit_print_precision(to, what, pe, md);
		fprintf(to, "\n");
	}
	if (o->rows_out) {
		ro.no_header = *o->rows_started;
		if (pmm_report_rows(o->rows_out, d, sel->step[sel->chosen].fit, j->res, o->rows_cols, o->nrows_cols,
				    &ro) != PMM_OK)
			code = PMM_EXIT_FAIL;
		*o->rows_started = 1;
	}
	return code;
}

/* Selects the terms of job j's design (with the forced terms of o), prints
 * its report and writes its rows with --write-rows. Returns the exit code,
 * or LEFT_OUT after the note when a condition's rows do not outnumber its
 * terms. */
static int select_and_report(const struct fit_job *j, const struct opts *o)
{
	const pmm_design *d = j->d;
	unsigned char fin[MAXTERMS] = {0}, fout[MAXTERMS] = {0};
	pmm_select_opts so;
	if (job_selection(j, o, fin, fout, &so))
		return PMM_EXIT_USAGE;
	size_t neligible = 0;
	for (size_t k = 0; k < d->p; k++)
		neligible += !fout[k];
	if (d->n <= neligible && neligible > 0) {
		fprintf(stderr, "pmm fit: %s: %zu observation rows for %zu terms: too few %s for the model "
				"(need more rows than terms)%s%s\n", j->title, d->n, neligible, d->named ? "rows" : "runs",
			j->lacks ? "; " : "", j->lacks ? j->lacks : "");
		return d->named ? PMM_EXIT_USAGE : LEFT_OUT;
	}
	char note[400];
	snprintf(note, sizeof note, "pmm %s fit; %s; rows: %s; alpha %g; R^2 %s", pmm_version(),
		 d->named ? "table columns as given" : "prime system (SNAME)", j->note_rows, so.alpha,
		 so.intercept_col >= 0 ? "centred (constant term present)" : "uncentred (no constant term)");
	pmm_select_result *sel = NULL;
	pmm_error err = {0};
	int st = pmm_select(d, &so, &sel, &err);
	int code = PMM_EXIT_OK;
	/* repeat runs: their pure error where it is the larger estimate */
	pmm_pure_error pe = {.dof = 0};
	if (st == PMM_OK && j->label && pmm_pure_error_rows(d, j->label, &pe) == PMM_OK)
		pmm_pure_error_apply(sel->step[sel->chosen].fit, &pe);
	if (sel)
		code = job_report(j, sel, &pe, note, o);
	if (st == PMM_ESINGULAR && sel && sel->nstep > 0) {
		char buf[512];
		pmm_regress_aliased_text(sel->step[0].fit, buf, sizeof buf);
		fprintf(stderr, "pmm fit: %s: collinear terms: %s\n", j->title, buf);
		code = PMM_EXIT_USAGE;
	} else if (st != PMM_OK) {
		/* the selection's message, with the condition's title before it */
		pmm_error named = err;
		snprintf(named.text, sizeof named.text, "%.200s: %.300s", j->title, err.text);
		code = pmm_cli_report("fit", st, &named);
	}
	pmm_select_result_free(sel);
	return code;
}

static int fit_condition(const pmm_campaign *c, const pmm_run_result *res, size_t nres,
			 const struct condition *cond, const pmm_term *terms, size_t p,
			 const struct opts *o)
{
	pmm_design *d = pmm_design_new(o->eq, terms, p);
	if (!d)
		return PMM_EXIT_FAIL;
	pmm_error err = {0};
	pmm_rows_opts ro;
	pmm_design_rows_default(&ro);
	ro.kind = o->rows;
	ro.K = o->K;
	ro.modes = o->modes;
	size_t nruns = 0;
	int K_used = 0;
	int st = pmm_design_add_runs(d, c, res, nres, cond->h_T, cond->Fn, &ro, &nruns, &K_used, &err);
	if (st != PMM_OK) {
		pmm_design_free(d);
		return pmm_cli_report("fit", st, &err);
	}
	if (K_used && K_used < o->K && o->rows != PMM_ROWS_SAMPLES)
		fprintf(stderr, "pmm fit: %s: runs analysed with %d harmonics: their rows use %d "
				"(not -k %d)\n", cond->label, K_used, K_used, o->K);
	const pmm_test_condition *tc = pmm_campaign_condition_find(cond->c, cond->h_T, cond->Fn);
	char title[400], kn[100], kv[200], h[PMM_REAL_TEXT_MAX], f[PMM_REAL_TEXT_MAX];
	snprintf(title, sizeof title, "Table 2: equation %c, mode %s, %s%s%sh/T %g, Fn %.4f: %zu runs, %zu rows",
		 "XYN"[o->eq], o->modes, tc && tc->name[0] ? "condition " : "", tc && tc->name[0] ? tc->name : "",
		 tc && tc->name[0] ? ", " : "", cond->h_T, cond->Fn, nruns, d->n);
	pmm_condition_span span;
	pmm_condition_span_of(res, nres, cond->h_T, cond->Fn, &span);
	char lacks[400];
	pmm_condition_lacks(&span, o->eq, terms, p, 1, 1, lacks, sizeof lacks);
	snprintf(kn, sizeof kn, "equation,modes,h_T,Fn");
	snprintf(kv, sizeof kv, "%c,%s,%s,%s", "XYN"[o->eq], o->modes, pmm_number_text(h, sizeof h, cond->h_T),
		 pmm_number_text(f, sizeof f, cond->Fn));
	static const char *const rows_text[PMM_ROWS_KIND_COUNT] = {
		[PMM_ROWS_HARMONIC] = "steady means and harmonic components",
		[PMM_ROWS_REBUILT] = "rebuilt time rows", [PMM_ROWS_SAMPLES] = "logged samples"};
	const char *rows = rows_text[o->rows];
	/* the repeat runs among the condition's rows (time rows are not pooled) */
	size_t *label = malloc((nres ? nres : 1) * sizeof *label);
	unsigned char *use = malloc(nres ? nres : 1);
	if (!label || !use) {
		free(label);
		free(use);
		pmm_design_free(d);
		return PMM_EXIT_FAIL;
	}
	for (size_t k = 0; k < nres; k++)
		use[k] = !res[k].flags && pmm_condition_has_run(&res[k], cond->h_T, cond->Fn) &&
			 strchr(o->modes, res[k].mode);
	int nrep = pmm_repeat_labels(c, res, nres, use, label) > 0;
	const struct fit_job job = {.d = d, .title = title, .note_rows = rows, .key_names = kn, .key_values = kv,
				    .lacks = lacks, .c = c, .res = res, .nres = nres, .label = nrep ? label : NULL};
	int code = select_and_report(&job, o);
	free(label);
	free(use);
	pmm_design_free(d);
	return code;
}

/* --table: the fit of a CSV table of named columns. */
static int fit_table(const struct opts *o)
{
	pmm_error err = {0};
	pmm_design *d = NULL;
	int st = pmm_design_read_table(o->table, o->response, o->terms, &d, &err);
	if (st != PMM_OK)
		return pmm_cli_report("fit", st, &err);
	char title[PMM_PATH_MAX + 200];
	snprintf(title, sizeof title, "Table 2: %s on %zu terms, table %s: %zu rows", o->response, d->p, o->table,
		 d->n);
	/* a table's columns are its own numbers: no 1e5 factor */
	struct opts to = *o;
	to.rep.scale = 1;
	const struct fit_job job = {.d = d, .title = title, .note_rows = "the table's rows"};
	int code = select_and_report(&job, &to);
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
			fprintf(stderr, "pmm fit: condition %s left out: its runs have the propeller "
					"astern (eta < 0), which identify X in eta alone, and no candidate term is "
					"(add 0 n nn to --terms to fit its astern block)\n", cond->label);
		else
			fprintf(stderr, "pmm fit: condition %s left out: its runs have the propeller "
					"astern (eta < 0), which identify X in eta alone (X'0, X'eta, X'eta eta) "
					"and nothing of %c\n", cond->label, "XYN"[o->eq]);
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
				fprintf(stderr, "pmm fit: condition %s (propeller astern): --force-%s "
						"'%s' does not apply (not a candidate in eta alone)\n",
					cond->label, pass ? "out" : "in", list[i]);
		}
	}
	return fit_condition(c, res, nres, cond, aterms, na, &ao);
}

/* Writes a file under a temporary name and renames it into place when
 * complete, so that a half-written file never looks finished. write returns
 * a PMM status. Returns PMM_OK or fills err. */
static int write_atomic(const char *path, int (*write)(FILE *, const void *), const void *ctx, pmm_error *err)
{
	char tmp[PMM_PATH_MAX + 16];
	if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "path too long");
	FILE *f = fopen(tmp, "w");
	if (!f)
		return pmm_error_set(err, PMM_EIO, tmp, 0, 0, "cannot write: %s", strerror(errno));
	int st = write(f, ctx);
	if (fclose(f) != 0 && st == PMM_OK)
		st = PMM_EIO;
	if (st == PMM_OK && rename(tmp, path) != 0)
		st = PMM_EIO;
	if (st != PMM_OK) {
		remove(tmp);
		return pmm_error_set(err, st, path, 0, 0, "cannot write the file (%s)", pmm_error_string(st));
	}
	return PMM_OK;
}

struct all_out {
	const pmm_campaign *c;
	const pmm_campaign_fit *f;
	const struct opts *o;
	int eq;
	char provenance[2048 + PMM_PATH_MAX];
};

static int write_coefficients(FILE *out, const void *ctx)
{
	const struct all_out *a = ctx;
	pmm_report_opts ro;
	pmm_report_default(&ro);
	ro.format = PMM_REPORT_CSV;
	return pmm_report_coefficients(out, a->f->model, a->eq, PMM_TABLE_VALUES, &ro);
}

static int write_stages(FILE *out, const void *ctx)
{
	const struct all_out *a = ctx;
	pmm_report_opts ro;
	pmm_report_default(&ro);
	ro.format = PMM_REPORT_CSV;
	ro.key_names = "equation,h_T,Fn,stage";
	int st = PMM_OK;
	for (size_t k = 0; k < a->f->ncond && st == PMM_OK; k++)
		for (int eq = 0; eq < 3 && st == PMM_OK; eq++)
			for (int s = 0; s < a->f->cond[k].nstage[eq] && st == PMM_OK; s++) {
				const pmm_fit_stage *sg = &a->f->cond[k].stage[eq][s];
				char kv[160], h[PMM_REAL_TEXT_MAX], fn[PMM_REAL_TEXT_MAX];
				snprintf(kv, sizeof kv, "%c,%s,%s,%s", "XYN"[eq], pmm_number_text(h, sizeof h, a->f->cond[k].h_T),
					 pmm_number_text(fn, sizeof fn, a->f->cond[k].Fn), sg->name);
				ro.key_values = kv;
				if (sg->sel)
					st = pmm_report_table2(out, sg->design, sg->sel, &ro);
				ro.no_header = 1;
			}
	return st;
}

static int write_left_out(FILE *out, const void *ctx)
{
	const struct all_out *a = ctx;
	fputs("run,flags\n", out);
	for (size_t i = 0; i < a->f->nleft; i++) {
		char flags[128];
		pmm_number_put_field(out, a->f->left[i].id);
		fputc(',', out);
		pmm_number_put_field(out, pmm_analysis_flags_text(a->f->left[i].flags, flags, sizeof flags));
		fputc('\n', out);
	}
	return ferror(out) ? PMM_EIO : PMM_OK;
}

static int write_provenance(FILE *out, const void *ctx)
{
	const struct all_out *a = ctx;
	fprintf(out, "%s\n", a->provenance);
	return ferror(out) ? PMM_EIO : PMM_OK;
}

/* -o DIR: the directory (made when it ends in '/'), or NULL when -o names
 * the model file itself. */
static int output_is_dir(const char *path)
{
	struct stat sb;
	size_t n = strlen(path);
	if (n && path[n - 1] == '/') {
		if (mkdir(path, 0777) != 0 && errno != EEXIST)
			return -1;
		return 1;
	}
	return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* -o DIR: every table of the fit as a file of its own (docs/outputs.md). */
static int write_all_dir(const pmm_campaign *c, const pmm_campaign_fit *f, const struct opts *o,
			 pmm_error *err)
{
	struct all_out a = {.c = c, .f = f, .o = o};
	char path[PMM_PATH_MAX + 64];
	const char *dir = o->output;
	const char *slash = dir[strlen(dir) - 1] == '/' ? "" : "/";
	snprintf(path, sizeof path, "%s%smodel.csv", dir, slash);
	int st = pmm_cli_model_write(f->model, path, err);
	for (int eq = 0; eq < 3 && st == PMM_OK; eq++) {
		a.eq = eq;
		snprintf(path, sizeof path, "%s%scoefficients-%c.csv", dir, slash, "XYN"[eq]);
		st = write_atomic(path, write_coefficients, &a, err);
	}
	if (st == PMM_OK) {
		snprintf(path, sizeof path, "%s%sstages.csv", dir, slash);
		st = write_atomic(path, write_stages, &a, err);
	}
	if (st == PMM_OK) {
		snprintf(path, sizeof path, "%s%sleft-out.csv", dir, slash);
		st = write_atomic(path, write_left_out, &a, err);
	}
	if (st == PMM_OK) {
		snprintf(a.provenance, sizeof a.provenance,
			 "program: pmm %s\ncommand: pmm fit --all\ncampaign: %s (%s)\nprocedure: %s\nselection: %s, "
			 "alpha %g\nconventions: prime system (SNAME); coefficients non-dimensional, plain values "
			 "(not x 1e5); t_value signed; R^2 centred only with the constant term 0; CSV as in "
			 "docs/outputs.md\nfiles: model.csv (docs/model-file.md), coefficients-X.csv, "
			 "coefficients-Y.csv, coefficients-N.csv (Tables 3-5), stages.csv (the Table-2 report of "
			 "every stage), left-out.csv (flagged runs)",
			 pmm_version(), c->name, c->path, pmm_campaign_fit_procedure_name(o->procedure),
			 pmm_select_method_name(o->sel.method),
			 o->sel.alpha);
		snprintf(path, sizeof path, "%s%sprovenance.txt", dir, slash);
		st = write_atomic(path, write_provenance, &a, err);
	}
	if (st == PMM_OK)
		fprintf(stderr, "pmm fit: model and tables written to %s (%zu conditions)\n", dir,
			pmm_model_condition_count(f->model));
	return st;
}

/* "lo to hi UNIT" to the step q (0.01 deg, 1e-4 for r'), or one value
 * when they agree there. */
static void put_span(FILE *out, const char *what, double lo, double hi, double scale, double q, const char *unit)
{
	char a[32], b[32];
	if (!(lo <= hi))
		return;
	snprintf(a, sizeof a, "%.4g", round(lo * scale / q) * q + 0.0);
	snprintf(b, sizeof b, "%.4g", round(hi * scale / q) * q + 0.0);
	if (!strcmp(a, b))
		fprintf(out, "; %s %s%s", what, a, unit);
	else
		fprintf(out, "; %s %s to %s%s", what, a, b, unit);
}

/* The conditions pmm fit --all formed, before it fits them (stderr): runs
 * per mode and the ranges of U, eta, drift, rudder and yaw rate. */
static void print_conditions(void *user, const pmm_campaign_fit *f)
{
	const pmm_campaign *c = user;
	fprintf(stderr, "pmm fit: %zu condition%s formed (by depth and nominal speed; docs/campaign-format.md):\n",
		f->ncond, f->ncond == 1 ? "" : "s");
	for (size_t k = 0; k < f->ncond; k++) {
		const pmm_fit_condition *fc = &f->cond[k];
		const pmm_condition_span *sp = &fc->span;
		fprintf(stderr, "pmm fit:   %s: %zu runs (", fc->label, fc->nruns);
		for (size_t g = 0, any = 0; g < PMM_MODE_COUNT; g++)
			if (sp->nmode[g])
				fprintf(stderr, "%s%c %zu", any++ ? ", " : "", pmm_mode_at(g)->letter, sp->nmode[g]);
		fprintf(stderr, ")");
		if (sp->nflagged)
			fprintf(stderr, ", %zu flagged", sp->nflagged);
		if (!isnan(fc->n0))
			fprintf(stderr, "; U0 %.4g m/s, n0 %.4g rps", fc->U0, fc->n0);
		put_span(stderr, "U", sp->lo[PMM_SPAN_U], sp->hi[PMM_SPAN_U], 1, 1e-4, " m/s");
		put_span(stderr, "eta", sp->lo[PMM_SPAN_ETA], sp->hi[PMM_SPAN_ETA], 1, 1e-3, "");
		put_span(stderr, "drift", sp->lo[PMM_SPAN_BETA], sp->hi[PMM_SPAN_BETA], 180 / M_PI, 0.01, " deg");
		put_span(stderr, "rudder", sp->lo[PMM_SPAN_DELTA], sp->hi[PMM_SPAN_DELTA], 180 / M_PI, 0.01, " deg");
		put_span(stderr, "r'", sp->lo[PMM_SPAN_R], sp->hi[PMM_SPAN_R], 1, 1e-4, "");
		fprintf(stderr, "%s\n", fc->regime == PMM_REGIME_ASTERN ? "; propeller astern" : "");
	}
	for (size_t k = 0; k < c->ncond; k++)
		if (c->cond[k].name[0] && !c->cond[k].nrun)
			fprintf(stderr, "pmm fit:   condition %s (%s line %ld) has no runs\n", c->cond[k].name, c->path,
				c->cond[k].line);
}

/* --all: the whole campaign, Tables 3-5 and the model file. */
static int fit_all(const pmm_campaign *c, const struct opts *o)
{
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.procedure = o->procedure;
	fo.nthreads = o->nthreads;
	fo.sel = o->sel;
	const int csv = o->rep.format == PMM_REPORT_CSV;
	if (csv && o->reports)
		return pmm_cli_usage_error("fit", "--reports with --format csv would put several tables in one "
						  "stream: use -o DIR (its stages.csv holds every stage's report)");
	int dir = o->output ? output_is_dir(o->output) : 0;
	if (dir < 0) {
		fprintf(stderr, "pmm fit: cannot make the directory %s: %s\n", o->output, strerror(errno));
		return PMM_EXIT_FAIL;
	}
	pmm_term terms[3][MAXTERMS];
	for (int eq = 0; eq < 3; eq++) {
		if (!o->eq_terms[eq])
			continue;
		pmm_error e = {0};
		size_t n;
		if (pmm_structure_parse_terms(o->eq_terms[eq], terms[eq], MAXTERMS, &n, &e) != PMM_OK) {
			fprintf(stderr, "pmm fit: --%c-terms, column %ld: %s\n", "xyn"[eq], e.column, e.text);
			return PMM_EXIT_USAGE;
		}
		fo.terms[eq] = terms[eq];
		fo.nterms[eq] = n;
	}
	if (o->condition) {
		int code = resolve_condition(c, o->condition, &fo.h_T, &fo.Fn);
		if (code)
			return code;
		fo.one = 1;
	}
	fo.formed = print_conditions;
	fo.user = (void *)c;
	pmm_error err = {0};
	pmm_campaign_fit *f = NULL;
	int st = pmm_campaign_fit_run(c, &fo, &f, &err);
	if (st != PMM_OK)
		return pmm_cli_report("fit", st, &err);
	pmm_cli_run_notes("fit", f->run, f->nrun);
	char note[300];
	snprintf(note, sizeof note, "pmm %s fit --all, %s procedure, selection %s; campaign '%s'", pmm_version(),
		 pmm_campaign_fit_procedure_name(o->procedure), pmm_select_method_name(o->sel.method), c->name);
	pmm_report_opts ro = o->rep;
	ro.note = note;
	for (size_t i = 0; i < f->nleft; i++) {
		char flags[128];
		fprintf(stderr, "pmm fit: run '%s' left out: flagged %s by the harmonic analysis\n", f->left[i].id,
			pmm_analysis_flags_text(f->left[i].flags, flags, sizeof flags));
	}
	int code = PMM_EXIT_OK;
	for (int eq = 0; eq < 3 && code == PMM_EXIT_OK; eq++) {
		/* CSV: the three equations in one table, one header */
		if (pmm_report_coefficients(stdout, f->model, eq, o->show, &ro) != PMM_OK)
			code = PMM_EXIT_FAIL;
		if (csv)
			ro.no_header = 1;
		else
			printf("\n");
	}
	pmm_cli_fit_notes("fit", f);
	if (code == PMM_EXIT_OK && pmm_fit_print_campaign_repeats(csv ? stderr : stdout, c, f,
								  o->rep.format == PMM_REPORT_MARKDOWN) != PMM_OK)
		code = PMM_EXIT_FAIL;
	if (f->nleft && !csv) {
		printf("left out (flagged by the harmonic analysis):");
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
					 "XYN"[eq], sg->name, f->cond[k].h_T, f->cond[k].Fn, sg->design->n);
				pmm_report_opts r2 = o->rep;
				r2.title = title;
				if (pmm_report_table2(stdout, sg->design, sg->sel, &r2) != PMM_OK)
					code = PMM_EXIT_FAIL;
				printf("\n");
			}
	if (code == PMM_EXIT_OK && o->output) {
		st = dir ? write_all_dir(c, f, o, &err) : pmm_cli_model_write(f->model, o->output, &err);
		if (st != PMM_OK) {
			code = pmm_cli_report("fit", st, &err);
			if (st == PMM_EIO)  /* the campaign was good: a failed write */
				code = PMM_EXIT_FAIL;
		} else if (!dir) {
			fprintf(stderr, "pmm fit: model written to %s (%zu conditions)\n", o->output, pmm_model_condition_count(f->model));
		}
	}
	pmm_campaign_fit_free(f);
	return code;
}

static int fit_main(int argc, char **argv, struct opts *o);

int cmd_fit(int argc, char **argv)
{
	struct opts o = {.eq = -1, .rows = PMM_ROWS_HARMONIC, .K = 1, .h_T = NAN, .nthreads = pmm_parallel_cores()};
	pmm_select_default(&o.sel);
	pmm_report_default(&o.rep);
	int st = parse_args(argc, argv, &o);
	if (st != 0)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	int csv_started = 0, rows_started = 0;
	o.csv_started = &csv_started;
	o.rows_started = &rows_started;
	char rows_tmp[PMM_PATH_MAX + 16] = "";
	if (o.write_rows) {
		/* written under a temporary name, renamed when complete */
		if ((size_t)snprintf(rows_tmp, sizeof rows_tmp, "%s.tmp", o.write_rows) >= sizeof rows_tmp ||
		    !(o.rows_out = fopen(rows_tmp, "w"))) {
			fprintf(stderr, "pmm fit: --write-rows %s: cannot write: %s\n", o.write_rows, strerror(errno));
			return PMM_EXIT_USAGE;
		}
	}
	int code = fit_main(argc, argv, &o);
	if (o.rows_out) {
		int bad = fclose(o.rows_out) != 0;
		if (code == PMM_EXIT_OK && (bad || rename(rows_tmp, o.write_rows) != 0)) {
			fprintf(stderr, "pmm fit: --write-rows %s: the write failed\n", o.write_rows);
			code = PMM_EXIT_FAIL;
		}
		if (code != PMM_EXIT_OK)
			remove(rows_tmp);
	}
	int wr = pmm_cli_flush_stdout();
	return code ? code : wr;
}

static int fit_main(int argc, char **argv, struct opts *op)
{
	struct opts o = *op;
	if (o.table)
		return fit_table(&o);
	pmm_term terms[MAXTERMS];
	size_t p = 0;
	int st;
	if (!o.all && (st = candidate_terms(&o, terms, &p)) != 0)
		return st;
	char names[MAXTERMS][PMM_TERM_TEXT_MAX];
	const char *cols[MAXTERMS];
	for (size_t j = 0; j < p; j++) {
		pmm_term_string(&terms[j], names[j], sizeof names[j]);
		cols[j] = names[j];
	}
	o.rows_cols = cols;
	o.nrows_cols = p;
	pmm_error err = {0};
	pmm_campaign *c;
	st = pmm_campaign_read(argv[optind], &c, &err);
	if (st != PMM_OK)
		return pmm_cli_report("fit", st, &err);
	if (o.all) {
		int code = fit_all(c, &o);
		pmm_campaign_free(c);
		return code;
	}
	size_t nrun = c->nrun ? c->nrun : 1;
	pmm_run_result *res = calloc(nrun, sizeof *res);
	unsigned char *want = calloc(nrun, 1);
	struct condition cond[MAXCOND];
	size_t nres = 0, ncond = 0;
	int code = res && want ? PMM_EXIT_OK : PMM_EXIT_FAIL;
	double h_one = NAN, fn_one = NAN;
	if (code == PMM_EXIT_OK && o.condition)
		code = resolve_condition(c, o.condition, &h_one, &fn_one);
	for (size_t i = 0; code == PMM_EXIT_OK && i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		want[i] = strchr(o.modes, r->mode) && (isnan(o.h_T) || fabs(r->h_T - o.h_T) <= 0.005);
	}
	if (code == PMM_EXIT_OK) {
		pmm_run_batch b = {.want = want, .nthreads = o.nthreads, .res = res};
		if ((st = pmm_analysis_runs(c, &b, &err)) != PMM_OK)
			code = pmm_cli_report("fit", st, &err);
		else
			pmm_cli_run_notes("fit", res, c->nrun);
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
				r->id, pmm_analysis_flags_text(res[nres].flags, f, sizeof f));
		}
		if (!isnan(h_one) && !pmm_condition_has_run(&res[nres], h_one, fn_one))
			continue;
		struct condition here = {.c = c};
		pmm_condition_of_run(&res[nres], &here.h_T, &here.Fn);
		pmm_campaign_condition_label(c, here.h_T, here.Fn, here.label, sizeof here.label);
		size_t k = 0;
		while (k < ncond && !same_condition(&res[nres], &cond[k]))
			k++;
		if (k == ncond && ncond < MAXCOND)
			cond[ncond++] = here;
		nres++;
	}
	if (code == PMM_EXIT_OK && ncond == 0) {
		fprintf(stderr, "pmm fit: no runs of mode(s) %s%s in %s\n", o.modes,
			!isnan(o.h_T) ? " at that h/T" : o.condition ? " in that condition" : "", c->path);
		code = PMM_EXIT_USAGE;
	}
	size_t nleft = 0;
	for (size_t k = 0; k < ncond && code == PMM_EXIT_OK; k++) {
		if (pmm_condition_regime(res, nres, cond[k].h_T, cond[k].Fn) == PMM_REGIME_AHEAD)
			code = fit_condition(c, res, nres, &cond[k], terms, p, &o);
		else
			code = fit_astern(c, res, nres, &cond[k], terms, p, &o);
		if (code == LEFT_OUT) {
			/* the note is written: the other conditions are fitted */
			nleft++;
			code = PMM_EXIT_OK;
		}
	}
	if (code == PMM_EXIT_OK && nleft == ncond && ncond > 0)
		code = PMM_EXIT_USAGE;  /* not one condition the data determine */
	free(res);
	free(want);
	pmm_campaign_free(c);
	return code;
}
