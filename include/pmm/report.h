/* pmm/report.h: the Table-2 significance report (the paper's Table 2): the
 * candidate models of one equation, mode and condition side by side, each
 * coefficient with its t ratio below it, insignificant terms (|t| < tT)
 * marked, the model statistics STD, F, FT, R, tT, and the selected model with
 * the reason. Text, Markdown and LaTeX for people; CSV as one tidy table
 * (one row per model and term, docs/outputs.md) for programs. Reports are written to a stream
 * the caller gives; the library prints nowhere else. */
#ifndef PMM_REPORT_H
#define PMM_REPORT_H

#include <pmm/design.h>
#include <pmm/model.h>
#include <pmm/number.h>
#include <pmm/select.h>
#include <stdio.h>

typedef enum pmm_report_format {
	PMM_REPORT_TEXT = 0,
	PMM_REPORT_MARKDOWN,
	PMM_REPORT_CSV,
	PMM_REPORT_LATEX,
	PMM_REPORT_FORMAT_COUNT
} pmm_report_format;

/* The output format of every report the library writes and of every table
 * the pmm program prints (one type for both). _parse reads "text",
 * "markdown" (or "md"), "csv", "latex" (or "tex"), -1 if unknown; _name gives
 * "text", "markdown", "csv", "latex", NULL for a value out of range. */
int pmm_report_format_parse(const char *s);
const char *pmm_report_format_name(int format);

typedef struct pmm_report_opts {
	pmm_report_format format;
	double scale;          /* coefficients are printed times this (1e5 by default) */
	const char *title;     /* e.g. "N, mode A, h/T 1.5, Fn 0.0655" */
	const char *note;      /* conventions line(s), printed under the title */
	int show_vif;          /* a VIF row under each model */
	/* CSV only (docs/outputs.md): one tidy table, header row first, no
	 * comment lines, plain values (scale, title and note are not used).
	 * key_names/key_values: leading columns, e.g. "h_T,Fn" and "1.5,0.0655"
	 * (already CSV text, same number of fields), so that several reports
	 * can share one table; no_header: leave out the header row (a report
	 * appended to one already written with the same keys). */
	const char *key_names, *key_values;
	int no_header;
} pmm_report_opts;

void pmm_report_default(pmm_report_opts *o);

/* Writes the report of selection sel on design d to f. Returns PMM_OK or
 * PMM_EIO when the stream fails.
 * The eta-children the selection folded into their parents (sel->eta_alias)
 * get a line each after the path: "note: N'v eta not determined: ..."
 * (pmm_select_eta_alias_text); in CSV the first model's step_reason names
 * them.
 * CSV: one row per model of the path and term in it, columns (after the
 * keys) model, chosen, term, estimate, std_error, t_value, p_value,
 * significant, vif, aliased, then the model's statistics repeated on each
 * of its rows: n_terms, n_obs, df_resid, sigma, F, F_crit, R, R2, adj_R2,
 * centred, AIC, BIC, PRESS, cond_number, t_crit, alpha, reason. */
int pmm_report_table2(FILE *f, const pmm_design *d, const pmm_select_result *sel,
		      const pmm_report_opts *o);

/* The diagnosis of a model that fits well as a whole but whose terms are not
 * significant (the paper's model 1): writes a sentence into buf, or an empty
 * string when the model is not in that state. Returns buf. */
char *pmm_report_collinearity(const pmm_regress_result *fit, char *buf, size_t size);

/* What a coefficient table shows under each value. _parse reads "values",
 * "se", "t" (-1 if unknown); _name gives them back, NULL out of range. */
enum pmm_table_show { PMM_TABLE_VALUES = 0, PMM_TABLE_SE = 1, PMM_TABLE_T = 2, PMM_TABLE_SHOW_COUNT };
int pmm_report_show_parse(const char *s);
const char *pmm_report_show_name(int show);

/* Writes the coefficient table of equation eq of model m, like the paper's
 * Tables 3-5: one row per term in the paper's notation (in the order of
 * eq. (5), other terms after), one column per condition (h/T, Fn, regime),
 * values times o->scale, and (show) the standard errors or t ratios in
 * brackets where the model has them; the mass property m' (Y, N) or nothing
 * (X) closes the table as in the paper. Terms a condition lacks print "-".
 * A coefficient whose note says it includes an eta-child (docs/model-file.md,
 * pmm_select_eta_note) gets a footnote under the table, one line each:
 * "h/T 1.5 Fn 0.0655: Y'v eta not determined: eta = 1 in the 10 runs that
 * determine Y'v; Y'v includes it" (text: after "note, ", Markdown: a list
 * item, LaTeX: a comment line); nothing when none has.
 * CSV: one row per condition and term the condition has, columns (after the
 * keys) equation, h_T, Fn, regime, term, estimate, std_error, t_value
 * (plain values; show is not used: every column is there; the mass
 * properties are in the model file, not in this table). */
int pmm_report_coefficients(FILE *f, const struct pmm_model *m, int eq, int show,
			    const pmm_report_opts *o);

/* Writes the rows a fit used, one CSV row each (docs/outputs.md): after o's
 * keys, run, mode, row_kind (steady: a steady run's row; mean, cos, sin: the
 * mean and the cos(k w t), sin(k w t) components of a dynamic run, k in
 * harmonic; time: a rebuilt or logged instant, t_s its time in s; row: a
 * row of a table design), one
 * column per name in cols (the value of the design column of that name, or
 * empty where d has none), response, weight (1: pmm's fits are ordinary
 * least squares), then from fit (the chosen model, whose rows are d's):
 * fitted, residual, leverage h_ii, studentized_residual e_i / (s
 * sqrt(1 - h_ii)) and cooks_distance r_i^2 h_ii / (rank (1 - h_ii)); empty
 * where undefined (h_ii = 1, a saturated fit). res gives the runs the rows
 * came from (run id and mode); NULL for a table design, whose run column is
 * the data row number from 1. cols NULL: d's own names. The header row comes
 * first unless o->no_header. Returns PMM_OK, PMM_EINVAL, or PMM_EIO. */
int pmm_report_rows(FILE *f, const pmm_design *d, const pmm_regress_result *fit,
		    const pmm_run_result *res, const char *const *cols, size_t ncols,
		    const pmm_report_opts *o);

#endif
