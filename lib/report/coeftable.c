/* Coefficient tables in the layout of the paper's Tables 3-5: terms down,
 * conditions across, values times 1e5, optionally with standard errors or
 * t ratios. Works on any model file, fitted or read from the paper. */
#include <pmm/report.h>
#include <pmm/structure.h>

#include <math.h>
#include <string.h>

#define MAXROWS 96

/* The rows: eq. (5)'s terms first (those present somewhere), then any other
 * term in order of first appearance. */
static size_t table_rows(const pmm_model *m, int eq, pmm_term *rows)
{
	pmm_term eq5[64];
	size_t n5 = 0, n = 0, nc = pmm_model_condition_count(m);
	pmm_structure_terms(eq, 0, eq5, 64, &n5);
	for (size_t i = 0; i < n5; i++)
		for (size_t k = 0; k < nc; k++)
			if (pmm_model_find_coef(m, k, eq, &eq5[i])) {
				rows[n++] = eq5[i];
				break;
			}
	for (size_t k = 0; k < nc; k++) {
		const pmm_condition *c = pmm_model_condition(m, k);
		for (size_t j = 0; j < c->ncoef[eq] && n < MAXROWS; j++) {
			int seen = 0;
			for (size_t i = 0; i < n && !seen; i++)
				seen = pmm_term_equal(&rows[i], &c->coef[eq][j].term);
			if (!seen)
				rows[n++] = c->coef[eq][j].term;
		}
	}
	return n;
}

static void sep(FILE *f, pmm_report_format fmt, int first)
{
	if (first)
		fputs(fmt == PMM_REPORT_MARKDOWN ? "| " : "", f);
	else
		fputs(fmt == PMM_REPORT_MARKDOWN ? " | " : fmt == PMM_REPORT_LATEX ? " & " : " ", f);
}

static void end(FILE *f, pmm_report_format fmt)
{
	fputs(fmt == PMM_REPORT_MARKDOWN ? " |\n" : fmt == PMM_REPORT_LATEX ? " \\\\\n" : "\n", f);
}

static void value_cell(FILE *f, const pmm_report_opts *o, const pmm_coef *c, int show)
{
	char buf[80];
	const int w = o->format == PMM_REPORT_TEXT ? 22 : 0;
	if (!c) {
		fprintf(f, "%*s", w, "-");
		return;
	}
	double extra = show == PMM_TABLE_SE ? c->se * o->scale : c->t;
	if (show && isfinite(extra))
		snprintf(buf, sizeof buf, show == PMM_TABLE_SE ? "%.1f (%.1f)" : "%.1f (%.2f)", c->value * o->scale,
			 show == PMM_TABLE_SE ? extra : fabs(extra));
	else
		snprintf(buf, sizeof buf, "%.1f", c->value * o->scale);
	fprintf(f, "%*s", w, buf);
}

/* The tidy CSV (report.h): one row per condition and term. */
static int coefficients_csv(FILE *f, const pmm_model *m, int eq, const pmm_term *rows, size_t nr,
			    const size_t *col, size_t nc, const pmm_report_opts *o)
{
	const int keys = o->key_names && o->key_names[0];
	if (!o->no_header)
		fprintf(f, "%s%sequation,h_T,Fn,regime,term,estimate,std_error,t_value\n", keys ? o->key_names : "",
			keys ? "," : "");
	for (size_t k = 0; k < nc; k++) {
		const pmm_condition *c = pmm_model_condition(m, col[k]);
		for (size_t i = 0; i < nr; i++) {
			const pmm_coef *cf = pmm_model_find_coef(m, col[k], eq, &rows[i]);
			if (!cf)
				continue;
			char name[PMM_TERM_TEXT_MAX];
			pmm_term_format(&rows[i], PMM_EQ_NONE, PMM_TERM_CANON, name, sizeof name);
			fprintf(f, "%s%s%c,", keys ? o->key_values : "", keys ? "," : "", "XYN"[eq]);
			pmm_number_put(f, c->h_T);
			fputc(',', f);
			pmm_number_put(f, c->Fn);
			fprintf(f, ",%s,", c->regime == PMM_REGIME_ASTERN ? "astern" : "ahead");
			pmm_number_put_field(f, name);
			const double v[3] = {cf->value, cf->se, cf->t};
			for (int j = 0; j < 3; j++) {
				fputc(',', f);
				pmm_number_put(f, v[j]);
			}
			fputc('\n', f);
		}
	}
	return ferror(f) ? PMM_EIO : PMM_OK;
}

/* Under the table, one line per eta-child that a coefficient includes
 * (its note, pmm_select_eta_note): "h/T 1.5 Fn 0.0655: Y'v eta not
 * determined: eta = 1 in the 11 runs that determine Y'v; Y'v includes it".
 * Nothing (not even a blank line) when no coefficient has such a note. */
static void footnotes(FILE *f, const pmm_model *m, int eq, const pmm_term *rows, size_t nr, const size_t *col,
		      size_t nc, const pmm_report_opts *o)
{
	const int md = o->format == PMM_REPORT_MARKDOWN;
	const char *lead = md ? "- " : o->format == PMM_REPORT_LATEX ? "% " : "note, ";
	int any = 0;
	for (size_t k = 0; k < nc; k++) {
		const pmm_condition *c = pmm_model_condition(m, col[k]);
		for (size_t i = 0; i < nr; i++) {
			const pmm_coef *cf = pmm_model_find_coef(m, col[k], eq, &rows[i]);
			pmm_select_eta_alias a;
			for (size_t w = 0; cf && pmm_select_eta_note_parse(cf->note, w, &a) == PMM_OK; w++) {
				char text[4 * PMM_TERM_TEXT_MAX + 160];
				a.parent_term = rows[i];
				pmm_select_eta_alias_text(&a, eq, md ? PMM_TERM_MARKDOWN : PMM_TERM_TEXT, text, sizeof text);
				fprintf(f, "%s%sh/T %g Fn %.4g%s: %s\n", any ? "" : "\n", lead, c->h_T, c->Fn,
					c->regime == PMM_REGIME_ASTERN ? " astern" : "", text);
				any = 1;
			}
		}
	}
}

int pmm_report_coefficients(FILE *f, const pmm_model *m, int eq, int show, const pmm_report_opts *o)
{
	if (!f || !m || !o || eq < PMM_EQ_X || eq > PMM_EQ_N)
		return PMM_EINVAL;
	pmm_term rows[MAXROWS];
	size_t nr = table_rows(m, eq, rows), nall = pmm_model_condition_count(m), nc = 0;
	size_t col[256];
	/* a condition without terms in this equation (an astern X overlay in the
	 * Y and N tables) gets no column */
	for (size_t k = 0; k < nall && nc < 256; k++)
		if (pmm_model_condition(m, k)->ncoef[eq] > 0)
			col[nc++] = k;
	if (o->format == PMM_REPORT_CSV)
		return coefficients_csv(f, m, eq, rows, nr, col, nc, o);
	const int style = o->format == PMM_REPORT_MARKDOWN ? PMM_TERM_MARKDOWN
			  : o->format == PMM_REPORT_LATEX  ? PMM_TERM_LATEX
							   : PMM_TERM_TEXT;
	const int md = o->format == PMM_REPORT_MARKDOWN;
	const char *lead = o->format == PMM_REPORT_LATEX ? "% " : "";
	const int text = o->format == PMM_REPORT_TEXT;
	/* Markdown: blank lines between the preamble lines, or they run together */
	fprintf(f, "%s%sTable %d: non-dimensional coefficients in equation %c, x %g%s\n%s", lead,
		md ? "### " : "", 3 + eq, "XYN"[eq], o->scale,
		show == PMM_TABLE_SE ? " (standard errors in brackets)" : show == PMM_TABLE_T ? " (|t| in brackets)" : "",
		md ? "\n" : "");
	if (o->note)
		fprintf(f, "%s%s\n%s", lead, o->note, md ? "\n" : "");
	if (o->format == PMM_REPORT_LATEX) {
		fprintf(f, "\\begin{tabular}{l");
		for (size_t k = 0; k < nc; k++)
			fputc('r', f);
		fprintf(f, "}\n\\hline\n");
	}
	sep(f, o->format, 1);
	fprintf(f, text ? "%-20s" : "%s", "term");
	for (size_t k = 0; k < nc; k++) {
		const pmm_condition *c = pmm_model_condition(m, col[k]);
		char h[96];
		snprintf(h, sizeof h, "h/T %g Fn %.4g%s", c->h_T, c->Fn, c->regime == PMM_REGIME_ASTERN ? " astern" : "");
		sep(f, o->format, 0);
		fprintf(f, text ? "%22s" : "%s", h);
	}
	end(f, o->format);
	if (md) {
		fputs("|---", f);
		for (size_t k = 0; k < nc; k++)
			fputs("|---", f);
		fputs("|\n", f);
	}
	if (o->format == PMM_REPORT_LATEX)
		fputs("\\hline\n", f);
	for (size_t i = 0; i < nr; i++) {
		char name[PMM_TERM_TEXT_MAX];
		pmm_term_format(&rows[i], eq, style, name, sizeof name);
		sep(f, o->format, 1);
		if (o->format == PMM_REPORT_LATEX)
			fprintf(f, "$%s$", name);
		else
			fprintf(f, text ? "%-20s" : "%s", name);
		for (size_t k = 0; k < nc; k++) {
			sep(f, o->format, 0);
			value_cell(f, o, pmm_model_find_coef(m, col[k], eq, &rows[i]), show);
		}
		end(f, o->format);
	}
	if (eq != PMM_EQ_X) {
		sep(f, o->format, 1);
		fprintf(f, text ? "%-20s" : "%s", o->format == PMM_REPORT_LATEX ? "$m'$" : "m'");
		for (size_t k = 0; k < nc; k++) {
			const pmm_condition *c = pmm_model_condition(m, col[k]);
			sep(f, o->format, 0);
			if (c->mass[PMM_MASS_M].source == PMM_SOURCE_NONE)
				fprintf(f, text ? "%22s" : "%s", "-");
			else
				fprintf(f, text ? "%22.1f" : "%.1f", c->mass[PMM_MASS_M].value * o->scale);
		}
		end(f, o->format);
	}
	if (o->format == PMM_REPORT_LATEX)
		fputs("\\hline\n\\end{tabular}\n", f);
	footnotes(f, m, eq, rows, nr, col, nc, o);
	return ferror(f) ? PMM_EIO : PMM_OK;
}
