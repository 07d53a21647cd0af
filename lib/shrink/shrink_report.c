/* The Table-2 layout for the remedies: one stage's candidate terms as
 * columns, one row per model (the selected model, least squares on all
 * candidates, ridge, truncated SVD) with the coefficients times the report
 * scale and their t ratios below, |t| < tT marked with a star (tT at the
 * model's effective residual degrees of freedom n - df), and per model the
 * effective degrees of freedom, the penalty or the directions kept, STD, R
 * (uncentred) and GCV. */
#include <pmm/report.h>
#include <pmm/shrink.h>

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <string.h>

/* One model's row: coefficient and t per candidate column (NAN = not in
 * the model) and its statistics. */
typedef struct row {
	char name[24];
	double coef[2 * PMM_FIT_MAX_TERMS], t[2 * PMM_FIT_MAX_TERMS];
	double df, lambda, std, r, gcv, tcrit;
	long k;
	const char *why;
} row;

static void row_selected(const pmm_shrink_stage *S, row *w)
{
	const pmm_regress_result *f = S->selected;
	snprintf(w->name, sizeof w->name, "selected");
	for (size_t j = 0, q = 0; j < S->design->p; j++) {
		w->coef[j] = w->t[j] = NAN;
		if (!S->chosen[j])
			continue;
		if (!f->coef[q].aliased) {
			w->coef[j] = f->coef[q].value;
			w->t[j] = f->coef[q].t;
		}
		q++;
	}
	double dfr = (double)f->df_resid;
	w->df = (double)f->rank;
	w->lambda = NAN;
	w->k = -1;
	w->std = f->s;
	w->r = f->r;
	w->gcv = dfr > 0 ? (double)f->n * f->rss / (dfr * dfr) : NAN;
	w->tcrit = f->t_crit;
	w->why = NULL;
}

static void row_fit(const pmm_shrink_stage *S, int m, row *w)
{
	static const char *const names[] = {"OLS, all terms", "ridge (GCV)", "tsvd (GCV)"};
	const pmm_shrink_fit *f = S->fit[m];
	snprintf(w->name, sizeof w->name, "%s", names[m]);
	w->why = f ? NULL : S->why[m];
	for (size_t j = 0; j < S->design->p; j++) {
		w->coef[j] = f ? f->coef[j] : NAN;
		w->t[j] = f ? f->t[j] : NAN;
	}
	w->df = f ? f->df : NAN;
	w->lambda = f && m == PMM_SHRINK_RIDGE ? f->lambda : NAN;
	w->k = f && m == PMM_SHRINK_TSVD ? (long)f->k : -1;
	w->std = f ? f->s : NAN;
	w->r = f ? f->r : NAN;
	w->gcv = f ? f->gcv : NAN;
	w->tcrit = f ? gsl_cdf_tdist_Qinv(0.025, (double)f->n - f->df) : NAN;
}

static void cell(FILE *f, int fmt, double v, int star)
{
	char b[32];
	if (isfinite(v))
		snprintf(b, sizeof b, "%.1f%s", v, star ? "*" : "");
	else
		snprintf(b, sizeof b, "-");
	fprintf(f, fmt == PMM_REPORT_MARKDOWN ? " %s |" : " %10s", b);
}

static void stats(FILE *f, int fmt, const row *w)
{
	char lk[32] = "-";
	if (isfinite(w->lambda))
		snprintf(lk, sizeof lk, "lambda %.3g", w->lambda);
	else if (w->k >= 0)
		snprintf(lk, sizeof lk, "k %ld", w->k);
	const char *fm = fmt == PMM_REPORT_MARKDOWN ? " %.2f | %s | %.3g | %.6f | %.3g |\n"
						  : "  %6.2f %-14s %9.3g %9.6f %9.3g\n";
	fprintf(f, fm, w->df, lk, w->std, w->r, w->gcv);
}

static void header(FILE *f, const pmm_shrink_stage *S, const pmm_report_opts *o)
{
	int fmt = o->format;
	char t[PMM_TERM_TEXT_MAX];
	if (fmt == PMM_REPORT_MARKDOWN)
		fprintf(f, "| model |");
	else
		fprintf(f, "%-16s", "model");
	for (size_t j = 0; j < S->design->p; j++) {
		pmm_term_format(&S->design->term[j], S->eq, PMM_TERM_TEXT, t, sizeof t);
		fprintf(f, fmt == PMM_REPORT_MARKDOWN ? " %s |" : " %10s", t);
	}
	if (fmt == PMM_REPORT_MARKDOWN) {
		fprintf(f, " df | lambda or k | STD | R | GCV |\n|---|");
		for (size_t j = 0; j < S->design->p + 5; j++)
			fprintf(f, "---|");
		fprintf(f, "\n");
	} else
		fprintf(f, "  %6s %-14s %9s %9s %9s\n", "df", "lambda or k", "STD", "R", "GCV");
}

static void model_rows(FILE *f, const pmm_shrink_stage *S, const row *w, const pmm_report_opts *o)
{
	int fmt = o->format;
	size_t p = S->design->p;
	fprintf(f, fmt == PMM_REPORT_MARKDOWN ? "| %s |" : "%-16s", w->name);
	for (size_t j = 0; j < p; j++)
		cell(f, fmt, w->coef[j] * o->scale, 0);
	stats(f, fmt, w);
	fprintf(f, fmt == PMM_REPORT_MARKDOWN ? "| t |" : "%-16s", "  t");
	for (size_t j = 0; j < p; j++)
		cell(f, fmt, w->t[j], fabs(w->t[j]) < w->tcrit);
	fprintf(f, fmt == PMM_REPORT_MARKDOWN ? " | | | | |\n" : "\n");
	if (w->why)
		fprintf(f, "  (%s: %s)\n", w->name, w->why);
}

/* CSV: one tidy row per model and term (shrink.h). */
static void csv_rows(FILE *f, const pmm_shrink_stage *S, const row *w, const pmm_report_opts *o)
{
	const int keys = o->key_names && o->key_names[0];
	for (size_t j = 0; j < S->design->p; j++) {
		if (!isfinite(w->coef[j]) && !w->why)
			continue;  /* not in this model */
		fprintf(f, "%s%s%c,", keys ? o->key_values : "", keys ? "," : "", "XYN"[S->eq]);
		pmm_number_put_field(f, S->name);
		fputc(',', f);
		pmm_number_put_field(f, w->name);
		fputc(',', f);
		pmm_number_put_field(f, S->design->name[j]);
		const double v[] = {w->coef[j], w->t[j], w->df, w->lambda, w->k >= 0 ? (double)w->k : NAN,
				    w->std, w->r, w->gcv};
		for (size_t q = 0; q < sizeof v / sizeof v[0]; q++) {
			fputc(',', f);
			pmm_number_put(f, v[q]);
		}
		fputc(',', f);
		pmm_number_put_field(f, w->why ? w->why : "");
		fputc('\n', f);
	}
}

static int report_csv(FILE *f, const pmm_shrink_stage *S, const pmm_report_opts *o)
{
	const int keys = o->key_names && o->key_names[0];
	if (!o->no_header)
		fprintf(f, "%s%sequation,stage,method,term,estimate,t_value,df,lambda,k,STD,R,GCV,note\n",
			keys ? o->key_names : "", keys ? "," : "");
	row w;
	row_selected(S, &w);
	csv_rows(f, S, &w, o);
	for (int m = 0; m < PMM_SHRINK_METHODS; m++) {
		row_fit(S, m, &w);
		csv_rows(f, S, &w, o);
	}
	return ferror(f) ? PMM_EIO : PMM_OK;
}

int pmm_shrink_report(FILE *f, const pmm_shrink_stage *S, const pmm_report_opts *o)
{
	if (!f || !S || !o)
		return PMM_EINVAL;
	if (o->format == PMM_REPORT_CSV)
		return report_csv(f, S, o);
	pmm_report_opts ro = *o;
	if (ro.format == PMM_REPORT_LATEX)
		ro.format = PMM_REPORT_MARKDOWN;
	if (!(ro.scale > 0))
		ro.scale = 1e5;
	fprintf(f, "%s%s%s stage of %c, %zu rows: coefficients x %g, t below (* |t| < tT at n - df); "
		   "df = tr(H); R uncentred\n", o->title ? o->title : "", o->title ? ": " : "", S->name,
		"XYN"[S->eq], S->design->n, ro.scale);
	if (ro.format == PMM_REPORT_MARKDOWN)
		fprintf(f, "\n");
	header(f, S, &ro);
	row w;
	row_selected(S, &w);
	model_rows(f, S, &w, &ro);
	for (int m = 0; m < PMM_SHRINK_METHODS; m++) {
		row_fit(S, m, &w);
		model_rows(f, S, &w, &ro);
	}
	fprintf(f, "\n");
	return ferror(f) ? PMM_EIO : PMM_OK;
}
