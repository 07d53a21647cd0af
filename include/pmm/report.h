/* pmm/report.h: the Table-2 significance report (the paper's Table 2): the
 * candidate models of one equation, mode and condition side by side, each
 * coefficient with its t ratio below it, insignificant terms (|t| < tT)
 * marked, the model statistics STD, F, FT, R, tT, and the selected model with
 * the reason. Text, Markdown, CSV and LaTeX. Reports are written to a stream
 * the caller gives; the library prints nowhere else. */
#ifndef PMM_REPORT_H
#define PMM_REPORT_H

#include <pmm/design.h>
#include <pmm/model.h>
#include <pmm/select.h>
#include <stdio.h>

typedef enum pmm_report_format {
	PMM_REPORT_TEXT = 0,
	PMM_REPORT_MARKDOWN,
	PMM_REPORT_CSV,
	PMM_REPORT_LATEX
} pmm_report_format;

/* Parses "text", "markdown" (or "md"), "csv", "latex"; -1 if unknown. */
int pmm_report_format_parse(const char *s);

typedef struct pmm_report_opts {
	pmm_report_format format;
	double scale;          /* coefficients are printed times this (1e5 by default) */
	const char *title;     /* e.g. "N, mode A, h/T 1.5, Fn 0.0655" */
	const char *note;      /* conventions line(s), printed under the title */
	int show_vif;          /* a VIF row under each model */
} pmm_report_opts;

void pmm_report_defaults(pmm_report_opts *o);

/* Writes the report of selection sel on design d to f. Returns PMM_OK or
 * PMM_EIO when the stream fails. */
int pmm_report_table2(FILE *f, const pmm_design *d, const pmm_select_result *sel,
		      const pmm_report_opts *o);

/* The diagnosis of a model that fits well as a whole but whose terms are not
 * significant (the paper's model 1): writes a sentence into buf, or an empty
 * string when the model is not in that state. Returns buf. */
char *pmm_report_collinearity(const pmm_regress_result *fit, char *buf, size_t size);

/* What a coefficient table shows under each value. */
enum { PMM_TABLE_VALUES = 0, PMM_TABLE_SE = 1, PMM_TABLE_T = 2 };

/* Writes the coefficient table of equation eq of model m, like the paper's
 * Tables 3-5: one row per term in the paper's notation (in the order of
 * eq. (5), other terms after), one column per condition (h/T, Fn, regime),
 * values times o->scale, and (show) the standard errors or t ratios in
 * brackets where the model has them; the mass property m' (Y, N) or nothing
 * (X) closes the table as in the paper. Terms a condition lacks print "-". */
int pmm_report_coefficients(FILE *f, const struct pmm_model *m, int eq, int show,
			    const pmm_report_opts *o);

#endif
