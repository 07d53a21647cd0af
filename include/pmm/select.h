/* pmm/select.h: term selection for one equation's regression, as the paper
 * does it (backward elimination by t) and as statistics tools do (forward and
 * bidirectional by partial F, all subsets by a criterion), under the parity
 * and, optionally, the hierarchy rules of the term algebra.
 *
 * Every procedure works on a design (pmm/design.h) whose columns are the
 * candidate terms, and is deterministic: ties are broken by column index, a
 * revisited model stops the search, and the path of models visited is
 * returned so that a Table-2 report can show it. Conventions (F-to-enter with
 * the larger model's MSE, F-to-remove, p-values, PEnter <= PRemove) are those
 * of reference-notes.md and docs/selection.md. */
#ifndef PMM_SELECT_H
#define PMM_SELECT_H

#include <pmm/design.h>
#include <pmm/regress.h>

typedef enum pmm_select_method {
	PMM_SELECT_NONE = 0,     /* fit the candidates as given */
	PMM_SELECT_BACKWARD,     /* drop the term with the smallest |t| while |t| < tT (the paper) */
	PMM_SELECT_FORWARD,      /* add the term with the largest F-to-enter while p < p_enter */
	PMM_SELECT_STEPWISE,     /* bidirectional (Efroymson): remove above p_remove, then add below p_enter */
	PMM_SELECT_SUBSETS,      /* all subsets: the best models of each size by a criterion */
	PMM_SELECT_METHOD_COUNT
} pmm_select_method;

typedef enum pmm_select_criterion {
	PMM_CRIT_ADJ_R2 = 0,
	PMM_CRIT_AIC,
	PMM_CRIT_BIC,
	PMM_CRIT_CP,             /* Mallows Cp with s^2 of the full candidate model */
	PMM_CRIT_PRESS,
	PMM_CRIT_COUNT
} pmm_select_criterion;

/* Names of the methods ("none", "backward", "forward", "stepwise",
 * "subsets") and criteria ("adjr2", "aic", "bic", "cp", "press"): _parse
 * gives the value (-1 if unknown), _name the name (NULL out of range). */
int pmm_select_method_parse(const char *s);
const char *pmm_select_method_name(int method);
int pmm_select_criterion_parse(const char *s);
const char *pmm_select_criterion_name(int criterion);

typedef struct pmm_select_opts {
	pmm_select_method method;
	pmm_select_criterion criterion; /* subsets: ranking across sizes */
	double alpha;            /* tT and FT; default 0.05 */
	double p_enter;          /* forward/stepwise; default 0.05 */
	double p_remove;         /* stepwise; default 0.10; must be >= p_enter */
	int hierarchy;           /* no term without its admissible one-factor-fewer parents among the candidates */
	int parity;              /* refuse candidates that break the parity rule (default on) */
	const unsigned char *force_in;  /* per column: always in the model (may be NULL) */
	const unsigned char *force_out; /* per column: never in the model (may be NULL) */
	int intercept_col;       /* the column of the constant term `0`, or -1 */
	size_t best_per_size;    /* subsets: models kept per size (default 3) */
	size_t max_steps;        /* safety bound on steps (default 1000) */
	/* Added after the first version of this header: */
	size_t max_size;         /* subsets: largest model size searched (0: all) */
} pmm_select_opts;

/* Defaults. A zero alpha, p_enter, p_remove, best_per_size or max_steps in
 * the options also means the default, as in pmm_regress_input. */
#define PMM_SELECT_ALPHA_DEFAULT 0.05
#define PMM_SELECT_P_ENTER_DEFAULT 0.05
#define PMM_SELECT_P_REMOVE_DEFAULT 0.10
#define PMM_SELECT_BEST_PER_SIZE_DEFAULT 3
#define PMM_SELECT_MAX_STEPS_DEFAULT 1000
/* All subsets: at most this many free (neither forced nor aliased)
 * candidates, i.e. about 10^12 subsets; more is PMM_ERANGE. */
#define PMM_SELECT_SUBSETS_MAX_FREE 40

/* Fills o with the defaults: method BACKWARD, criterion BIC, alpha 0.05,
 * p_enter 0.05, p_remove 0.10, hierarchy off, parity on, nothing forced,
 * intercept_col -1, best_per_size 3, max_steps 1000, max_size 0 (all). */
void pmm_select_defaults(pmm_select_opts *o);

/* One model visited: which columns, its fit, and why the search moved on.
 * fit->coef[] lists the columns in (in[j] != 0) in increasing column order.
 * The empty model (k == 0: where forward and stepwise searches start when
 * nothing is forced in) has a fit too, with ncol 0, no coefficients,
 * rss = tss = sum y^2 (uncentred), R^2 0, and F, t_crit, f_crit NaN. A
 * model holding the column o->intercept_col is fitted with that column as
 * its intercept (centred R^2, F and VIF), any other without (uncentred). */
typedef struct pmm_select_step {
	unsigned char *in;       /* per column: in the model */
	size_t k;                /* number of columns in */
	pmm_regress_result *fit; /* dense fit of that model (owned) */
	double criterion;        /* subsets: the criterion value; else NAN */
	int changed;             /* column added or removed to reach this model, -1 for the first */
	int added;               /* 1 added, 0 removed */
	char why[160];           /* e.g. "removed vnn: |t| = 0.47 < tT = 2.056" */
	/* Added after the first version of this header: */
	double stat;             /* the statistic that decided the move: |t| (backward),
				    F-to-enter or F-to-remove (forward, stepwise); else NAN */
	double p_value;          /* its p-value (two-sided t, or Q_F(F; 1, df)); else NAN */
} pmm_select_step;

typedef struct pmm_select_result {
	size_t p;                /* candidate columns */
	size_t nstep;
	pmm_select_step *step;   /* the path (backward/forward/stepwise), or the best models by size (subsets) */
	size_t chosen;           /* index into step of the selected model */
	char why[240];           /* why the chosen model was chosen */
	/* Added after the first version of this header: */
	size_t n_evaluated;      /* models whose RSS the search computed (subsets:
				    every subset visited; searches: every
				    candidate move scored) */
} pmm_select_result;

/* Runs the selection on design d. On success *out is owned by the caller
 * (pmm_select_result_free). o may be NULL for the defaults. Errors:
 * PMM_EINVAL (options inconsistent, e.g. p_remove < p_enter for STEPWISE,
 * a term forced both in and out), PMM_ERANGE (all subsets over more than
 * PMM_SELECT_SUBSETS_MAX_FREE free candidates), PMM_EDATA (a candidate
 * breaks parity while parity is on; too few rows: every search fits the
 * model of all candidates not forced out, so n must exceed their number; a
 * forced-in term aliased with the others; everything forced out), with err
 * text naming the terms. Hierarchy: a term's parents are its one-factor-
 * fewer terms (v|v|n: v|v|, vn, |v|n) that are admissible in d->eq and
 * among the candidates left (not forced out, not aliased); the constant is
 * nobody's parent; under hierarchy the parents of a forced-in term are
 * forced in too. A rank-deficient candidate set is not an error
 * for the searches (aliased terms are dropped first, and said so); for
 * PMM_SELECT_NONE it is PMM_ESINGULAR with the fit still returned. */
int pmm_select(const pmm_design *d, const pmm_select_opts *o, pmm_select_result **out,
	       pmm_error *err);
void pmm_select_result_free(pmm_select_result *r);

#endif
