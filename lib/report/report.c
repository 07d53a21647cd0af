/* The Table-2 significance report. One layout, four encodings: a table of
 * models (rows) by candidate terms (columns), coefficient rows with t-ratio
 * rows beneath them, then the model statistics, the path's reasons and the
 * choice. Insignificant terms carry a '*' (Markdown and LaTeX: emphasis). */
#include <pmm/report.h>

#include "names.h"

#include <math.h>
#include <string.h>

static const char *const format_names[PMM_REPORT_FORMAT_COUNT] = {
	[PMM_REPORT_TEXT] = "text", [PMM_REPORT_MARKDOWN] = "markdown", [PMM_REPORT_CSV] = "csv",
	[PMM_REPORT_LATEX] = "latex"};
/* the short spellings a command line also takes */
static const char *const format_aliases[PMM_REPORT_FORMAT_COUNT] = {[PMM_REPORT_MARKDOWN] = "md",
								    [PMM_REPORT_LATEX] = "tex"};

int pmm_report_format_parse(const char *s)
{
	int f = pmm_name_index(s, format_names, PMM_REPORT_FORMAT_COUNT);
	return f >= 0 ? f : pmm_name_index(s, format_aliases, PMM_REPORT_FORMAT_COUNT);
}

const char *pmm_report_format_name(int format)
{
	return pmm_name_at(format_names, PMM_REPORT_FORMAT_COUNT, format);
}

static const char *const show_names[PMM_TABLE_SHOW_COUNT] = {
	[PMM_TABLE_VALUES] = "values", [PMM_TABLE_SE] = "se", [PMM_TABLE_T] = "t"};

PMM_NAME_PAIR(pmm_report_show_parse, pmm_report_show_name, show_names, PMM_TABLE_SHOW_COUNT)

void pmm_report_default(pmm_report_opts *o)
{
	memset(o, 0, sizeof *o);
	o->format = PMM_REPORT_TEXT;
	o->scale = 1e5;
}

char *pmm_report_collinearity(const pmm_regress_result *fit, char *buf, size_t size)
{
	buf[0] = '\0';
	if (!fit || fit->saturated || fit->rank == 0)
		return buf;
	size_t weak = 0, est = 0;
	double vmax = 0;
	for (size_t j = 0; j < fit->ncol; j++) {
		if (fit->coef[j].aliased)
			continue;
		est++;
		if (fabs(fit->coef[j].t) < fit->t_crit)
			weak++;
		if (fit->coef[j].vif > vmax)
			vmax = fit->coef[j].vif;
	}
	if (fit->f > fit->f_crit && 2 * weak >= est && weak > 0)
		snprintf(buf, size,
			 "the model fits as a whole (R = %.4f, F = %.4g > FT = %.3g) yet %zu of its %zu "
			 "coefficients have |t| < tT = %.3f: the information is spread over correlated "
			 "terms (multicollinearity: largest VIF %.3g, condition number %.3g), so no single "
			 "coefficient is determined; drop terms rather than trust them",
			 fit->r, fit->f, fit->f_crit, weak, est, fit->t_crit, vmax, fit->cond);
	return buf;
}

/* The fitted coefficient of candidate column j in a step, or NULL. The fit
 * holds the step's columns in candidate order. */
static const pmm_regress_coef *coef_of(const pmm_select_step *s, size_t j)
{
	if (!s->in[j] || !s->fit)
		return NULL;
	size_t idx = 0;
	for (size_t i = 0; i < j; i++)
		idx += s->in[i] ? 1 : 0;
	return idx < s->fit->ncol ? &s->fit->coef[idx] : NULL;
}

struct enc {
	const char *sep, *begin, *end;   /* cell separator, row begin/end */
};

static struct enc encoding(pmm_report_format f)
{
	switch (f) {
	case PMM_REPORT_MARKDOWN: return (struct enc){" | ", "| ", " |\n"};
	case PMM_REPORT_LATEX: return (struct enc){" & ", "", " \\\\\n"};
	default: return (struct enc){" ", "", "\n"};
	}
}

static void cell(FILE *f, const struct enc *e, int first, int width, const char *s)
{
	if (!first)
		fputs(e->sep, f);
	if (width > 0)
		fprintf(f, "%*s", width, s);
	else
		fputs(s, f);
}

static void num(char *buf, size_t n, double v, const char *fmt)
{
	if (isnan(v))
		snprintf(buf, n, "-");
	else if (isinf(v))
		snprintf(buf, n, v > 0 ? "inf" : "-inf");
	else
		snprintf(buf, n, fmt, v);
}

static void header(FILE *f, const pmm_design *d, const pmm_report_opts *o, const struct enc *e, int w)
{
	int style = o->format == PMM_REPORT_MARKDOWN ? PMM_TERM_MARKDOWN
		    : o->format == PMM_REPORT_LATEX  ? PMM_TERM_LATEX
						     : PMM_TERM_TEXT;
	fputs(e->begin, f);
	cell(f, e, 1, o->format == PMM_REPORT_TEXT ? 6 : 0, "model");
	for (size_t j = 0; j < d->p; j++) {
		char t[PMM_TERM_TEXT_MAX], lt[PMM_TERM_TEXT_MAX + 4];
		if (d->named)  /* a table design: its column names */
			snprintf(t, sizeof t, "%s", d->name[j]);
		else
			pmm_term_format(&d->term[j], d->eq, style, t, sizeof t);
		if (o->format == PMM_REPORT_LATEX && !d->named)
			snprintf(lt, sizeof lt, "$%s$", t);
		else
			snprintf(lt, sizeof lt, "%s", t);
		cell(f, e, 0, w, lt);
	}
	static const char *const stats[] = {"k", "STD", "F", "FT", "R", "tT"};
	for (int i = 0; i < 6; i++)
		cell(f, e, 0, o->format == PMM_REPORT_TEXT ? (i == 0 ? 3 : 10) : 0, stats[i]);
	fputs(e->end, f);
	if (o->format == PMM_REPORT_MARKDOWN) {
		fputs("|", f);
		for (size_t j = 0; j < d->p + 7; j++)
			fputs("---|", f);
		fputs("\n", f);
	}
}

static void model_rows(FILE *f, const pmm_design *d, const pmm_select_step *s, size_t number,
		       const pmm_report_opts *o, const struct enc *e, int w, int chosen)
{
	const pmm_regress_result *fit = s->fit;
	const int text = o->format == PMM_REPORT_TEXT;
	char buf[64], label[32];
	const int nrows = o->show_vif ? 3 : 2;
	for (int row = 0; row < nrows; row++) {
		fputs(e->begin, f);
		snprintf(label, sizeof label, "%zu%s", number, chosen ? "<" : "");
		cell(f, e, 1, text ? 6 : 0, row == 0 ? label : (row == 1 ? "t" : "VIF"));
		for (size_t j = 0; j < d->p; j++) {
			const pmm_regress_coef *c = coef_of(s, j);
			if (!c) {
				cell(f, e, 0, w, "-");
				continue;
			}
			if (c->aliased) {
				cell(f, e, 0, w, "aliased");
				continue;
			}
			if (row == 0) {
				/* x 1e5 coefficients to 0.1 as the paper; a table's
				 * own numbers to 5 digits */
				num(buf, sizeof buf, c->value * o->scale, d->named ? "%.5g" : "%.1f");
			} else if (row == 1) {
				int weak = fabs(c->t) < fit->t_crit;
				char t[48];
				num(t, sizeof t, fabs(c->t), "%.2f");
				if (o->format == PMM_REPORT_MARKDOWN && weak)
					snprintf(buf, sizeof buf, "*%s*", t);
				else if (o->format == PMM_REPORT_LATEX && weak)
					snprintf(buf, sizeof buf, "\\textit{%s}", t);
				else
					snprintf(buf, sizeof buf, "%s%s", t, weak ? "*" : "");
			} else {
				num(buf, sizeof buf, c->vif, "%.3g");
			}
			cell(f, e, 0, w, buf);
		}
		if (row == 0) {
			snprintf(buf, sizeof buf, "%zu", s->k);
			cell(f, e, 0, text ? 3 : 0, buf);
			const double v[5] = {fit->s, fit->f, fit->f_crit, fit->r, fit->t_crit};
			const char *fmts[5] = {"%.3g", "%.1f", "%.2f", "%.4f", "%.3f"};
			for (int i = 0; i < 5; i++) {
				num(buf, sizeof buf, v[i], fmts[i]);
				cell(f, e, 0, text ? 10 : 0, buf);
			}
		} else {
			for (int i = 0; i < 6; i++)
				cell(f, e, 0, text ? (i == 0 ? 3 : 10) : 0, "");
		}
		fputs(e->end, f);
	}
}

/* CSV: the tidy table (see report.h), one row per model and term. */
static void csv_keys(FILE *f, const char *keys)
{
	if (keys && keys[0]) {
		fputs(keys, f);
		fputc(',', f);
	}
}

static int table2_csv(FILE *f, const pmm_design *d, const pmm_select_result *sel, const pmm_report_opts *o)
{
	if (!o->no_header) {
		csv_keys(f, o->key_names);
		fputs("model,chosen,term,estimate,std_error,t_value,p_value,significant,vif,aliased,"
		      "n_terms,n_obs,df_resid,sigma,F,F_crit,R,R2,adj_R2,centred,AIC,BIC,PRESS,cond_number,"
		      "t_crit,alpha,step_reason,choice_reason\n", f);
	}
	for (size_t i = 0; i < sel->nstep; i++) {
		const pmm_select_step *s = &sel->step[i];
		const pmm_regress_result *fit = s->fit;
		if (!fit)
			continue;
		for (size_t j = 0; j < d->p; j++) {
			const pmm_regress_coef *c = coef_of(s, j);
			if (!c)
				continue;
			csv_keys(f, o->key_values);
			fprintf(f, "%zu,%d,", i + 1, i == sel->chosen);
			pmm_number_put_field(f, d->name[j]);  /* the canonical term, or a table's column */
			const double nan = NAN;
			const double v[5] = {c->aliased ? nan : c->value, c->aliased ? nan : c->se,
					     c->aliased ? nan : c->t, c->aliased ? nan : c->p_value,
					     c->aliased ? nan : c->vif};
			for (int k = 0; k < 4; k++) {
				fputc(',', f);
				pmm_number_put(f, v[k]);
			}
			fputc(',', f);
			if (!c->aliased && isfinite(c->t) && isfinite(fit->t_crit))
				fprintf(f, "%d", fabs(c->t) >= fit->t_crit);
			fputc(',', f);
			pmm_number_put(f, v[4]);
			fprintf(f, ",%d,%zu,%zu,%zu", c->aliased, s->k, fit->n, fit->df_resid);
			const double m[6] = {fit->s, fit->f, fit->f_crit, fit->r, fit->r2, fit->adj_r2};
			for (int k = 0; k < 6; k++) {
				fputc(',', f);
				pmm_number_put(f, m[k]);
			}
			fprintf(f, ",%d", fit->has_intercept ? 1 : 0);
			const double m2[6] = {fit->aic, fit->bic, fit->press, fit->cond, fit->t_crit, fit->alpha};
			for (int k = 0; k < 6; k++) {
				fputc(',', f);
				pmm_number_put(f, m2[k]);
			}
			fputc(',', f);
			pmm_number_put_field(f, s->why);
			fputc(',', f);
			pmm_number_put_field(f, i == sel->chosen ? sel->why : "");
			fputc('\n', f);
		}
	}
	return ferror(f) ? PMM_EIO : PMM_OK;
}

int pmm_report_table2(FILE *f, const pmm_design *d, const pmm_select_result *sel,
		      const pmm_report_opts *o)
{
	if (!f || !d || !sel || !o)
		return PMM_EINVAL;
	if (o->format == PMM_REPORT_CSV)
		return table2_csv(f, d, sel, o);
	const struct enc e = encoding(o->format);
	const int text = o->format == PMM_REPORT_TEXT;
	const int w = text ? 10 : 0;
	const int md = o->format == PMM_REPORT_MARKDOWN;
	const char *lead = o->format == PMM_REPORT_LATEX ? "% " : "";
	/* Markdown: a blank line after each preamble line, or they run together
	 * into one paragraph */
	if (o->title)
		fprintf(f, "%s%s%s\n%s", lead, md ? "### " : "", o->title, md ? "\n" : "");
	if (o->note)
		fprintf(f, "%s%s\n%s", lead, o->note, md ? "\n" : "");
	fprintf(f, "%scoefficients x %g; t ratios (absolute) below, insignificant ones (|t| < tT) marked; "
		"the chosen model is marked <\n\n", lead, o->scale);
	if (o->format == PMM_REPORT_LATEX) {
		fprintf(f, "\\begin{tabular}{l");
		for (size_t j = 0; j < d->p + 6; j++)
			fputc('r', f);
		fprintf(f, "}\n\\hline\n");
	}
	header(f, d, o, &e, w);
	if (o->format == PMM_REPORT_LATEX)
		fprintf(f, "\\hline\n");
	for (size_t i = 0; i < sel->nstep; i++)
		model_rows(f, d, &sel->step[i], i + 1, o, &e, w, i == sel->chosen);
	if (o->format == PMM_REPORT_LATEX)
		fprintf(f, "\\hline\n\\end{tabular}\n");
	fputc('\n', f);
	/* Markdown: the path as a list, one item per line */
	const char *item = md ? "- " : lead;
	for (size_t i = 0; i < sel->nstep; i++)
		if (sel->step[i].why[0])
			fprintf(f, "%smodel %zu: %s\n", item, i + 1, sel->step[i].why);
	char diag[600];
	for (size_t i = 0; i < sel->nstep; i++)
		if (pmm_report_collinearity(sel->step[i].fit, diag, sizeof diag)[0]) {
			fprintf(f, "%smodel %zu: %s\n", item, i + 1, diag);
			break;
		}
	/* the eta-children folded into their parents: the model shows the
	 * parent, which includes the child */
	for (size_t a = 0; !d->named && a < sel->n_eta_alias; a++) {
		char line[4 * PMM_TERM_TEXT_MAX + 160];
		pmm_select_eta_alias_text(&sel->eta_alias[a], d->eq, md ? PMM_TERM_MARKDOWN : PMM_TERM_TEXT, line,
					  sizeof line);
		fprintf(f, "%snote: %s\n", item, line);
	}
	fprintf(f, "%schosen: model %zu: %s\n", item, sel->chosen + 1, sel->why);
	return ferror(f) ? PMM_EIO : PMM_OK;
}
