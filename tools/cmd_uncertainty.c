/* pmm uncertainty: the table a towing tank's report carries. Fits the
 * campaign (as pmm fit --all), lays the inputs stated in [uncertainty] (or
 * in --inputs FILE) on the runs through the whole chain, and prints per
 * derivative the value, each input's contribution, the bias and precision
 * parts, the combined and expanded uncertainty and its share of the value,
 * with the Monte Carlo result beside the linear one; per run, the
 * uncertainty of each harmonic component. Text, Markdown, LaTeX or tidy
 * CSV; a bar chart of the contributions with --plot. */
#include "commands.h"

#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/plot.h>
#include <pmm/uncertainty.h>
#include <pmm/version.h>

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm uncertainty [OPTIONS] CAMPAIGN\n"
	"The uncertainty of every derivative and every run's harmonic components, as\n"
	"ISO GUM and ITTC 7.5-02-06-04 lay it out: each input stated in the campaign's\n"
	"[uncertainty] section moved by its standard uncertainty through the whole\n"
	"chain (every affected run analysed again, every stage refitted on its chosen\n"
	"terms), its contribution, the bias part (inputs common to all runs), the\n"
	"precision part (repeat runs where there are any, else the regression's\n"
	"scatter), the combined and expanded (k = 2) uncertainty; a Monte Carlo over\n"
	"the inputs (GUM Supplement 1) beside it (docs/uncertainty.md).\n"
	"\n"
	"  -u, --inputs FILE     an [uncertainty] file laid over the campaign's own\n"
	"  -n, --draws N         Monte Carlo draws (default 1000; 0: linear only)\n"
	"      --seed S          seed of the random streams (default 1)\n"
	"  -j, --threads N       threads (default: the online cores)\n"
	"  -k, --coverage K      coverage factor (default 2)\n"
	"      --procedure P     sequential (default) or joint (as pmm fit --all)\n"
	"  -t, --table T         derivatives, runs or both (default both; csv: one of\n"
	"                        derivatives (default) or runs, each a tidy table)\n"
	"  -f, --format FMT      text (default), markdown, latex or csv\n"
	"      --plot FILE       bar chart of the contributions per derivative (.png,\n"
	"                        .svg, .pdf; docs/plots.md)\n"
	"  -q, --quiet           no progress on stderr\n"
	"  -h, --help            this help\n"
	"\n"
	"Text, Markdown and LaTeX print prime values times 1e5; CSV prints them as\n"
	"they are (%.17g), one row per derivative (or per run and component), a header\n"
	"row first. Exit status: 0 ok, 1 a failed computation, 2 bad usage or bad input.\n";

enum { TAB_DERIV = 1, TAB_RUNS = 2 };
/* --table derivatives, runs, both: choice i is the tables i + 1 */
_Static_assert(TAB_DERIV == 1 && TAB_RUNS == 2, "--table's choices are its tables less one");

struct opts {
	const char *campaign, *inputs, *plot;
	pmm_report_format fmt;
	int tables, tables_given, procedure, quiet;
	pmm_unc_opts u;
};

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option lo[] = {
		{"inputs", required_argument, NULL, 'u'}, {"draws", required_argument, NULL, 'n'},
		{"seed", required_argument, NULL, 'S'}, {"threads", required_argument, NULL, 'j'},
		{"coverage", required_argument, NULL, 'k'}, {"procedure", required_argument, NULL, 'P'},
		{"table", required_argument, NULL, 't'}, {"format", required_argument, NULL, 'f'},
		{"plot", required_argument, NULL, 'p'}, {"quiet", no_argument, NULL, 'q'},
		{"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
	static const char *const tables[] = {"derivatives", "runs", "both"};
	*o = (struct opts){.fmt = PMM_REPORT_TEXT};
	pmm_unc_opts_default(&o->u);
	o->u.nthreads = pmm_parallel_cores();
	int ch;
	long n;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "u:n:j:k:t:f:qh", lo, NULL)) != -1) {
		switch (ch) {
		case 'u': o->inputs = optarg; break;
		case 'n':
			if (pmm_cli_parse_int(optarg, 0, 10000000, &n))
				return pmm_cli_usage_error("uncertainty", "--draws: a whole number >= 0");
			o->u.ndraws = (size_t)n;
			break;
		case 'S':
			if (pmm_cli_parse_int(optarg, 0, 2147483647L, &n))
				return pmm_cli_usage_error("uncertainty", "--seed: a whole number >= 0");
			o->u.seed = (uint64_t)n;
			break;
		case 'j':
			if (pmm_cli_parse_threads("uncertainty", optarg, &o->u.nthreads))
				return PMM_EXIT_USAGE;
			break;
		case 'k':
			if (pmm_cli_parse_double(optarg, &o->u.k) || !(o->u.k > 0))
				return pmm_cli_usage_error("uncertainty", "--coverage: a number > 0");
			break;
		case 'P':
			if (pmm_cli_parse_procedure("uncertainty", optarg, &o->procedure))
				return PMM_EXIT_USAGE;
			break;
		case 't':
			o->tables_given = 1;
			/* derivatives, runs or both: TAB_DERIV, TAB_RUNS or the two */
			if ((o->tables = 1 + pmm_cli_choice(optarg, tables, 3)) == 0)
				return pmm_cli_usage_error("uncertainty", "--table '%s': derivatives, runs or both", optarg);
			break;
		case 'f':
			if (pmm_cli_parse_format("uncertainty", optarg, PMM_CLI_FORMATS_ALL, &o->fmt))
				return PMM_EXIT_USAGE;
			break;
		case 'p': o->plot = optarg; break;
		case 'q': o->quiet = 1; break;
		default: return pmm_cli_other_option("uncertainty", ch, usage_text);
		}
	}
	if (pmm_cli_operands("uncertainty", argc, argv, "one CAMPAIGN", &o->campaign, NULL))
		return PMM_EXIT_USAGE;
	if (!o->tables_given)
		o->tables = o->fmt == PMM_REPORT_CSV ? TAB_DERIV : TAB_DERIV | TAB_RUNS;
	if (o->fmt == PMM_REPORT_CSV && o->tables == (TAB_DERIV | TAB_RUNS))
		return pmm_cli_usage_error("uncertainty", "csv writes one tidy table: --table derivatives or runs");
	return 0;
}

/* ---- output ---- */

static const char *comp_force[3] = {"X'", "Y'", "N'"};
static const char *comp_part[3] = {"mean", "in", "out"};

/* One reported harmonic component of a run: component q (force q / 3, part
 * q % 3) of result ur, of campaign run run; k is the place of the walk. */
struct comp {
	size_t k;
	const pmm_unc_run *ur;
	const pmm_run *run;
	int q;
};

/* The next reported component of r's runs into *x (start from k = 0): every
 * component of a dynamic run, the mean ones of a steady run. 0 at the end. */
static int next_comp(const pmm_campaign *c, const pmm_unc_result *r, struct comp *x)
{
	for (; x->k < r->nrun * PMM_UNC_NCOMP; x->k++) {
		x->ur = &r->run[x->k / PMM_UNC_NCOMP];
		x->run = &c->run[x->ur->run];
		x->q = (int)(x->k % PMM_UNC_NCOMP);
		if (pmm_mode_is_dynamic(x->run->mode) || x->q % 3 == 0) {
			x->k++;
			return 1;
		}
	}
	return 0;
}

static int stated(const pmm_unc_spec *sp, int s)
{
	return sp->in[s].set && sp->in[s].u > 0;
}

static void term_name(const pmm_unc_coef *u, int style, char *buf, size_t size)
{
	if (pmm_term_format(&u->term, u->eq, style, buf, size) != PMM_OK)
		snprintf(buf, size, "?");
}

static double share(const pmm_unc_coef *u)
{
	return u->value != 0 ? 100 * u->U / fabs(u->value) : NAN;
}

static void csv_derivatives(const pmm_unc_result *r)
{
	printf("h_T,Fn,equation,term,stage,value,fit_se");
	for (int s = 0; s < PMM_UNC_COUNT; s++)
		printf(",u_%s", pmm_unc_key(s));
	printf(",bias,per_run,precision,precision_from,u,k,U,U_share_pct,mc_n,mc_mean,mc_u,mc_q2.5,mc_q97.5\n");
	for (size_t i = 0; i < r->ncoef; i++) {
		const pmm_unc_coef *u = &r->coef[i];
		const pmm_fit_condition *fc = &r->fit->cond[u->cond];
		char t[PMM_TERM_TEXT_MAX];
		pmm_term_string(&u->term, t, sizeof t);
		printf("%g,%.4f,%c,%s,%s,%.17g,%.17g", fc->h_T, fc->Fn, "XYN"[u->eq], t, u->stage, u->value, u->fit_se);
		for (int s = 0; s < PMM_UNC_COUNT; s++)
			printf(",%.17g", u->contrib[s]);
		printf(",%.17g,%.17g,%.17g,%s,%.17g,%g,%.17g,%.17g,%zu", u->bias, u->per_run, u->precision,
		       r->precision_method == PMM_UNC_PREC_REPEATS ? "repeats" : "regression", u->u, r->k, u->U,
		       share(u), u->mc.n);
		if (u->mc.n)
			printf(",%.17g,%.17g,%.17g,%.17g\n", u->mc.mean, u->mc.sd, u->mc.q025, u->mc.q975);
		else
			printf(",,,,\n");
	}
}

static void csv_runs(const pmm_campaign *c, const pmm_unc_result *r)
{
	printf("run,mode,h_T,force,component,value");
	for (int s = 0; s < PMM_UNC_COUNT; s++)
		printf(",u_%s", pmm_unc_key(s));
	printf(",bias,precision,u,k,U\n");
	for (struct comp x = {0}; next_comp(c, r, &x);) {
		const pmm_unc_run *ur = x.ur;
		printf("%s,%c,%g,%c,%s,%.17g", x.run->id, x.run->mode, x.run->h_T, "XYN"[x.q / 3], comp_part[x.q % 3],
		       ur->value[x.q]);
		for (int s = 0; s < PMM_UNC_COUNT; s++)
			printf(",%.17g", ur->contrib[x.q][s]);
		printf(",%.17g,%.17g,%.17g,%g,%.17g\n", ur->bias[x.q], ur->precision[x.q], ur->u[x.q], r->k,
		       r->k * ur->u[x.q]);
	}
}

/* Text, Markdown and LaTeX: one table per condition, x 1e5. */
struct style {
	const char *open, *sep, *close, *rule_open, *rule_cell, *rule_close;
	int term_style;
};

static const struct style text_style = {"", "  ", "\n", NULL, NULL, NULL, PMM_TERM_TEXT};
static const struct style md_style = {"| ", " | ", " |\n", "|", "---|", "\n", PMM_TERM_MARKDOWN};
static const struct style tex_style = {"", " & ", " \\\\\n", NULL, NULL, NULL, PMM_TERM_LATEX};

static void cell(const struct style *st, int first, int width, const char *s)
{
	if (!first)
		fputs(st->sep, stdout);
	if (st == &text_style)
		printf("%*s", width, s);
	else
		fputs(s, stdout);
}

static void num_cell(const struct style *st, int width, double v, const char *fmt)
{
	char b[64];
	if (isfinite(v))
		snprintf(b, sizeof b, fmt, v);
	else
		snprintf(b, sizeof b, "-");
	cell(st, 0, width, b);
}

static int ncols_deriv(const pmm_unc_spec *sp, int mc)
{
	int n = 0;
	for (int s = 0; s < PMM_UNC_COUNT; s++)
		n += stated(sp, s);
	return n + 7 + (mc ? 3 : 0);
}

static void table_derivatives(const struct style *st, const pmm_unc_spec *sp, const pmm_unc_result *r,
			      size_t cond)
{
	const pmm_fit_condition *fc = &r->fit->cond[cond];
	const int mc = r->ndraws > 0;
	const char *pct = st == &tex_style ? "\\%" : "%";
	char b[128];
	if (st == &tex_style) {
		printf("\n%% h/T %g, Fn %.4f: values and uncertainties x 1e5\n\\begin{tabular}{l", fc->h_T, fc->Fn);
		for (int i = 1; i < ncols_deriv(sp, mc); i++)
			putchar('r');
		printf("}\n\\hline\n");
	} else {
		printf("\n%sh/T %g, Fn %.4f (%s): values and uncertainties x 1e5, precision from the %s\n\n",
		       st == &md_style ? "**" : "", fc->h_T, fc->Fn, fc->regime == PMM_REGIME_ASTERN ? "astern" : "ahead",
		       r->precision_method == PMM_UNC_PREC_REPEATS ? "repeat runs" : "regression");
		if (st == &md_style)
			printf("\n");
	}
	fputs(st->open, stdout);
	cell(st, 1, -18, "derivative");
	cell(st, 0, 10, "value");
	for (int s = 0; s < PMM_UNC_COUNT; s++)
		if (stated(sp, s)) {
			snprintf(b, sizeof b, "%s%s", pmm_unc_key(s), sp->in[s].per_run ? "*" : "");
			cell(st, 0, 9, b);
		}
	cell(st, 0, 9, "bias");
	cell(st, 0, 9, "precision");
	cell(st, 0, 9, "u");
	snprintf(b, sizeof b, "U (k=%g)", r->k);
	cell(st, 0, 9, b);
	snprintf(b, sizeof b, "U/|value| %s", pct);
	cell(st, 0, 10, b);
	if (mc) {
		cell(st, 0, 9, "MC u");
		cell(st, 0, 10, "MC 2.5 %");
		cell(st, 0, 10, "MC 97.5 %");
	}
	fputs(st->close, stdout);
	if (st->rule_open) {
		fputs(st->rule_open, stdout);
		for (int i = 0; i < ncols_deriv(sp, mc); i++)
			fputs(st->rule_cell, stdout);
		fputs(st->rule_close, stdout);
	}
	if (st == &tex_style)
		printf("\\hline\n");
	for (size_t i = r->cond_first[cond]; i < r->cond_first[cond] + r->cond_n[cond]; i++) {
		const pmm_unc_coef *u = &r->coef[i];
		char t[PMM_TERM_TEXT_MAX + 4];
		if (st == &tex_style) {
			t[0] = '$';
			term_name(u, st->term_style, t + 1, PMM_TERM_TEXT_MAX);
			size_t l = strlen(t);
			t[l] = '$';
			t[l + 1] = '\0';
		} else {
			term_name(u, st->term_style, t, PMM_TERM_TEXT_MAX);
		}
		fputs(st->open, stdout);
		cell(st, 1, -18, t);
		num_cell(st, 10, u->value * 1e5, "%.2f");
		for (int s = 0; s < PMM_UNC_COUNT; s++)
			if (stated(sp, s))
				num_cell(st, 9, u->contrib[s] * 1e5, "%.3f");
		num_cell(st, 9, u->bias * 1e5, "%.3f");
		num_cell(st, 9, u->precision * 1e5, "%.3f");
		num_cell(st, 9, u->u * 1e5, "%.3f");
		num_cell(st, 9, u->U * 1e5, "%.3f");
		num_cell(st, 10, share(u), "%.2f");
		if (mc) {
			num_cell(st, 9, u->mc.sd * 1e5, "%.3f");
			num_cell(st, 10, u->mc.q025 * 1e5, "%.2f");
			num_cell(st, 10, u->mc.q975 * 1e5, "%.2f");
		}
		fputs(st->close, stdout);
	}
	if (st == &tex_style)
		printf("\\hline\n\\end{tabular}\n");
}

static void table_runs(const struct style *st, const pmm_campaign *c, const pmm_unc_result *r)
{
	if (st == &tex_style)
		printf("\n%% harmonic components of the runs (prime, x 1e5): value, bias, precision, u\n"
		       "\\begin{tabular}{lllrrrr}\n\\hline\n");
	else
		printf("\n%sHarmonic components of the runs: prime values and standard uncertainties x 1e5\n\n",
		       st == &md_style ? "**" : "");
	fputs(st->open, stdout);
	cell(st, 1, -12, "run");
	cell(st, 0, 4, "mode");
	cell(st, 0, 10, "component");
	cell(st, 0, 10, "value");
	cell(st, 0, 9, "bias");
	cell(st, 0, 9, "precision");
	cell(st, 0, 9, "u");
	fputs(st->close, stdout);
	if (st->rule_open)
		printf("|---|---|---|---|---|---|---|\n");
	if (st == &tex_style)
		printf("\\hline\n");
	for (struct comp x = {0}; next_comp(c, r, &x);) {
		char m[4] = {(char)x.run->mode, 0}, comp[16];
		snprintf(comp, sizeof comp, "%s %s", comp_force[x.q / 3], comp_part[x.q % 3]);
		fputs(st->open, stdout);
		cell(st, 1, -12, x.run->id);
		cell(st, 0, 4, m);
		cell(st, 0, 10, comp);
		num_cell(st, 10, x.ur->value[x.q] * 1e5, "%.2f");
		num_cell(st, 9, x.ur->bias[x.q] * 1e5, "%.3f");
		num_cell(st, 9, x.ur->precision[x.q] * 1e5, "%.3f");
		num_cell(st, 9, x.ur->u[x.q] * 1e5, "%.3f");
		fputs(st->close, stdout);
	}
	if (st == &tex_style)
		printf("\\hline\n\\end{tabular}\n");
}

static void preamble(const struct opts *o, const pmm_unc_spec *sp, const pmm_unc_result *r)
{
	const char *lead = o->fmt == PMM_REPORT_MARKDOWN ? "" : o->fmt == PMM_REPORT_LATEX ? "% " : "# ";
	printf("%spmm %s uncertainty: campaign %s, %s procedure; linear propagation (+-u through the whole "
	       "chain)%s", lead, pmm_version(), o->campaign, pmm_campaign_fit_procedure_name(o->procedure),
	       r->ndraws ? "" : "\n");
	if (r->ndraws)
		printf(" and Monte Carlo, %zu draws, seed %llu\n", r->ndraws, (unsigned long long)o->u.seed);
	printf("%s%s", o->fmt == PMM_REPORT_MARKDOWN ? "\n" : "", lead);
	printf("inputs (standard uncertainties; * independent per run, shown in the scatter and not added to u):");
	int any = 0;
	for (int s = 0; s < PMM_UNC_COUNT; s++) {
		if (!stated(sp, s))
			continue;
		const pmm_unc_input *in = &sp->in[s];
		double f;
		const char *unit = pmm_unc_unit(s, &f);
		printf("%s %s %.4g %s %s %s", any ? ";" : "", pmm_unc_key(s), in->basis ? 100 * in->u : in->u * f,
		       in->basis ? "%" : unit, in->dist == PMM_UNC_RECTANGULAR ? "rectangular" : "normal",
		       in->per_run ? "per run" : "bias");
		any = 1;
	}
	printf("%s\n", any ? "" : " none stated: only the precision");
	if (!isnan(r->rho_table))
		printf("%s%swater %s at %g C: ITTC table rho %.4f kg/m^3, d rho/dT %.4f kg/m^3/K; the fit used rho "
		       "%.4f%s\n", o->fmt == PMM_REPORT_MARKDOWN ? "\n" : "", lead, sp->water == PMM_WATER_SALT ? "salt" : "fresh",
		       sp->temperature, r->rho_table, r->drho_dt, r->rho,
		       fabs(r->rho_table - r->rho) > 0.5 ? " (differs from the table: check [ship] rho)" : "");
	printf("%s%sprecision (type A) from the %s", o->fmt == PMM_REPORT_MARKDOWN ? "\n" : "", lead,
	       r->precision_method == PMM_UNC_PREC_REPEATS ? "repeat runs" : "regression's scatter");
	if (r->precision_method == PMM_UNC_PREC_REPEATS)
		printf(" (%zu repeat groups; modes without repeats: the regression)", r->nrepeat_groups);
	printf("; u = sqrt(bias^2 + precision^2), U = %g u\n", r->k);
	if (r->n_failed)
		printf("%s%s%zu of %zu draws failed; first: %s\n", o->fmt == PMM_REPORT_MARKDOWN ? "\n" : "", lead, r->n_failed,
		       r->ndraws, r->first_failure);
	if (r->note[0])
		printf("%s%s%s\n", o->fmt == PMM_REPORT_MARKDOWN ? "\n" : "", lead, r->note);
}

static void print_all(const struct opts *o, const pmm_campaign *c, const pmm_unc_spec *sp,
		      const pmm_unc_result *r)
{
	if (o->fmt == PMM_REPORT_CSV) {
		if (o->tables == TAB_DERIV)
			csv_derivatives(r);
		else
			csv_runs(c, r);
		return;
	}
	const struct style *st = o->fmt == PMM_REPORT_MARKDOWN ? &md_style : o->fmt == PMM_REPORT_LATEX ? &tex_style : &text_style;
	preamble(o, sp, r);
	if (o->tables & TAB_DERIV)
		for (size_t k = 0; k < r->ncond; k++)
			if (r->cond_n[k])
				table_derivatives(st, sp, r, k);
	if (o->tables & TAB_RUNS)
		table_runs(st, c, r);
}

static int progress(void *user, size_t done, size_t total)
{
	(void)user;
	if (done == total || done % 50 == 0)
		fprintf(stderr, "\rpmm uncertainty: %zu/%zu draws%s", done, total, done == total ? "\n" : "");
	return 0;
}

int cmd_uncertainty(int argc, char **argv)
{
	struct opts o;
	int st = parse_args(argc, argv, &o);
	if (st)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	pmm_error err = {0};
	pmm_campaign *c = NULL;
	st = pmm_campaign_read(o.campaign, &c, &err);
	if (st)
		return pmm_cli_report("uncertainty", st, &err);
	pmm_unc_spec sp = c->uncertainty;
	if (o.inputs && (st = pmm_unc_spec_read(o.inputs, &sp, &err))) {
		pmm_campaign_free(c);
		return pmm_cli_report("uncertainty", st, &err);
	}
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	fo.procedure = o.procedure;
	fo.nthreads = o.u.nthreads;
	if (!o.quiet && o.u.ndraws >= 100)
		o.u.progress = progress;
	pmm_unc_result *r = NULL;
	st = pmm_uncertainty_run(c, &sp, &fo, &o.u, &r, &err);
	if (st) {
		pmm_campaign_free(c);
		return pmm_cli_report("uncertainty", st, &err);
	}
	if (r->fit) {
		pmm_cli_run_notes("uncertainty", r->fit->run, r->fit->nrun);
		pmm_cli_fit_notes("uncertainty", r->fit);
	}
	print_all(&o, c, &sp, r);
	int rc = 0;
	if (o.plot) {
		pmm_plot *p = NULL;
		st = pmm_uncertainty_plot(r, &p, &err);
		if (st == PMM_OK)
			st = pmm_plot_write(p, o.plot, &err);
		pmm_plot_free(p);
		if (st)
			rc = pmm_cli_report("uncertainty", st, &err);
	}
	int wr = pmm_cli_flush_stdout();
	pmm_unc_result_free(r);
	pmm_campaign_free(c);
	return rc ? rc : wr;
}
