/* The Table-2 significance report. One layout, four encodings: a table of
 * models (rows) by candidate terms (columns), coefficient rows with t-ratio
 * rows beneath them, then the model statistics, the path's reasons and the
 * choice. Insignificant terms carry a '*' (Markdown and LaTeX: emphasis). */
#include <pmm/report.h>

#include <math.h>
#include <string.h>

int pmm_report_format_parse(const char *s)
{
	if (!s)
		return -1;
	if (!strcmp(s, "text"))
		return PMM_REPORT_TEXT;
	if (!strcmp(s, "markdown") || !strcmp(s, "md"))
		return PMM_REPORT_MARKDOWN;
	if (!strcmp(s, "csv"))
		return PMM_REPORT_CSV;
	if (!strcmp(s, "latex") || !strcmp(s, "tex"))
		return PMM_REPORT_LATEX;
	return -1;
}

void pmm_report_defaults(pmm_report_opts *o)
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
	case PMM_REPORT_CSV: return (struct enc){",", "", "\n"};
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
		    : o->format == PMM_REPORT_CSV    ? PMM_TERM_CANON
						     : PMM_TERM_TEXT;
	fputs(e->begin, f);
	cell(f, e, 1, o->format == PMM_REPORT_TEXT ? 6 : 0, "model");
	if (o->format == PMM_REPORT_CSV)
		cell(f, e, 0, 0, "row");
	for (size_t j = 0; j < d->p; j++) {
		char t[PMM_TERM_TEXT_MAX], lt[PMM_TERM_TEXT_MAX + 4];
		pmm_term_format(&d->term[j], o->format == PMM_REPORT_CSV ? PMM_EQ_NONE : d->eq, style, t,
				sizeof t);
		if (o->format == PMM_REPORT_LATEX)
			snprintf(lt, sizeof lt, "$%s$", t);
		else
			snprintf(lt, sizeof lt, "%s", t);
		cell(f, e, 0, w, lt);
	}
	static const char *const stats[] = {"k", "STD", "F", "FT", "R", "tT"};
	for (int i = 0; i < 6; i++)
		cell(f, e, 0, o->format == PMM_REPORT_TEXT ? (i == 0 ? 3 : 10) : 0, stats[i]);
	if (o->format == PMM_REPORT_CSV) {
		static const char *const more[] = {"R2", "adj_R2", "AIC", "BIC", "PRESS", "cond", "n", "df"};
		for (int i = 0; i < 8; i++)
			cell(f, e, 0, 0, more[i]);
	}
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
	const int text = o->format == PMM_REPORT_TEXT, csv = o->format == PMM_REPORT_CSV;
	char buf[64], label[32];
	const int nrows = o->show_vif ? 3 : 2;
	for (int row = 0; row < nrows; row++) {
		fputs(e->begin, f);
		snprintf(label, sizeof label, "%zu%s", number, chosen && !csv ? "<" : "");
		cell(f, e, 1, text ? 6 : 0, row == 0 || csv ? label : (row == 1 ? "t" : "VIF"));
		if (csv)
			cell(f, e, 0, 0, row == 0 ? "coef" : row == 1 ? "t" : "vif");
		for (size_t j = 0; j < d->p; j++) {
			const pmm_regress_coef *c = coef_of(s, j);
			if (!c) {
				cell(f, e, 0, w, csv ? "" : "-");
				continue;
			}
			if (c->aliased) {
				cell(f, e, 0, w, "aliased");
				continue;
			}
			if (row == 0) {
				num(buf, sizeof buf, c->value * o->scale, csv ? "%.10g" : "%.1f");
			} else if (row == 1) {
				int weak = fabs(c->t) < fit->t_crit;
				char t[48];
				num(t, sizeof t, fabs(c->t), csv ? "%.6g" : "%.2f");
				if (csv)
					snprintf(buf, sizeof buf, "%s", t);
				else if (o->format == PMM_REPORT_MARKDOWN && weak)
					snprintf(buf, sizeof buf, "*%s*", t);
				else if (o->format == PMM_REPORT_LATEX && weak)
					snprintf(buf, sizeof buf, "\\textit{%s}", t);
				else
					snprintf(buf, sizeof buf, "%s%s", t, weak ? "*" : "");
			} else {
				num(buf, sizeof buf, c->vif, csv ? "%.6g" : "%.3g");
			}
			cell(f, e, 0, w, buf);
		}
		if (row == 0 || csv) {
			snprintf(buf, sizeof buf, "%zu", s->k);
			cell(f, e, 0, text ? 3 : 0, buf);
			const double v[5] = {fit->s, fit->f, fit->f_crit, fit->r, fit->t_crit};
			const char *fmts[5] = {"%.3g", "%.1f", "%.2f", "%.4f", "%.3f"};
			for (int i = 0; i < 5; i++) {
				num(buf, sizeof buf, v[i], csv ? "%.10g" : fmts[i]);
				cell(f, e, 0, text ? 10 : 0, buf);
			}
			if (csv) {
				const double m[6] = {fit->r2, fit->adj_r2, fit->aic, fit->bic, fit->press, fit->cond};
				for (int i = 0; i < 6; i++) {
					num(buf, sizeof buf, m[i], "%.10g");
					cell(f, e, 0, 0, buf);
				}
				snprintf(buf, sizeof buf, "%zu", fit->n);
				cell(f, e, 0, 0, buf);
				snprintf(buf, sizeof buf, "%zu", fit->df_resid);
				cell(f, e, 0, 0, buf);
			}
		} else {
			for (int i = 0; i < 6; i++)
				cell(f, e, 0, text ? (i == 0 ? 3 : 10) : 0, "");
		}
		fputs(e->end, f);
	}
}

int pmm_report_table2(FILE *f, const pmm_design *d, const pmm_select_result *sel,
		      const pmm_report_opts *o)
{
	if (!f || !d || !sel || !o)
		return PMM_EINVAL;
	const struct enc e = encoding(o->format);
	const int text = o->format == PMM_REPORT_TEXT;
	const int w = text ? 10 : 0;
	const char *lead = o->format == PMM_REPORT_CSV ? "# " : o->format == PMM_REPORT_LATEX ? "% " : "";
	if (o->title)
		fprintf(f, "%s%s%s\n", lead, o->format == PMM_REPORT_MARKDOWN ? "### " : "", o->title);
	if (o->note)
		fprintf(f, "%s%s\n", lead, o->note);
	fprintf(f, "%scoefficients x %g; t ratios (absolute) below%s; the chosen model is marked <%s\n\n",
		lead, o->scale, o->format == PMM_REPORT_CSV ? "" : ", insignificant ones (|t| < tT) marked",
		o->format == PMM_REPORT_CSV ? " (see the 'chosen' line)" : "");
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
	for (size_t i = 0; i < sel->nstep; i++)
		if (sel->step[i].why[0])
			fprintf(f, "%smodel %zu: %s\n", lead, i + 1, sel->step[i].why);
	char diag[600];
	for (size_t i = 0; i < sel->nstep; i++)
		if (pmm_report_collinearity(sel->step[i].fit, diag, sizeof diag)[0]) {
			fprintf(f, "%smodel %zu: %s\n", lead, i + 1, diag);
			break;
		}
	fprintf(f, "%schosen: model %zu: %s\n", lead, sel->chosen + 1, sel->why);
	return ferror(f) ? PMM_EIO : PMM_OK;
}
