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
	double eta_tol;          /* eta-children (below): the largest RMS relative variation of
				    eta^k over the parent's rows at which eta counts as constant
				    (0: PMM_SELECT_ETA_TOL_DEFAULT; negative: off, the pivoted QR
				    alone decides) */
} pmm_select_opts;

/* Defaults. A zero alpha, p_enter, p_remove, best_per_size or max_steps in
 * the options also means the default, as in pmm_regress_input. */
#define PMM_SELECT_ALPHA_DEFAULT 0.05
#define PMM_SELECT_P_ENTER_DEFAULT 0.05
#define PMM_SELECT_P_REMOVE_DEFAULT 0.10
#define PMM_SELECT_BEST_PER_SIZE_DEFAULT 3
#define PMM_SELECT_MAX_STEPS_DEFAULT 1000
#define PMM_SELECT_ETA_TOL_DEFAULT 0.01
/* All subsets: at most this many free (neither forced nor aliased)
 * candidates, i.e. about 10^12 subsets; more is PMM_ERANGE. */
#define PMM_SELECT_SUBSETS_MAX_FREE 40

/* Fills o with the defaults: method BACKWARD, criterion BIC, alpha 0.05,
 * p_enter 0.05, p_remove 0.10, hierarchy off, parity on, nothing forced,
 * intercept_col -1, best_per_size 3, max_steps 1000, max_size 0 (all). */
void pmm_select_default(pmm_select_opts *o);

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
	size_t n_eta_alias;      /* eta-children folded into their parents (below) */
	struct pmm_select_eta_alias *eta_alias; /* n_eta_alias records, owned */
} pmm_select_result;

/* An eta-child folded into its parent before any search (docs/selection.md,
 * section 1): the child term is the parent times eta^k (vn = v eta, vnn =
 * v eta^2, n = 0 eta), and eta does not vary over the rows that determine
 * the parent (those where its column is not zero), so the child's column is
 * factor times the parent's and the two cannot be told apart. The parent
 * stays a candidate and its coefficient includes factor times the child's;
 * the child leaves the candidate set. spread is the RMS relative variation
 * of eta^k over those rows, weighted by the parent's squared column:
 * |child - factor parent| / (|factor| |parent|), at most o->eta_tol. */
typedef struct pmm_select_eta_alias {
	size_t child, parent;    /* design columns ((size_t)-1 when read from a note) */
	pmm_term child_term, parent_term;
	int k;                   /* child = parent eta^k */
	double factor;           /* eta^k, least squares over the rows */
	double spread;
	size_t nruns;            /* runs with a row where the parent is not zero */
} pmm_select_eta_alias;

/* The sentence for people, in style (pmm_term_style; CANON gives bare
 * terms, the others the equation's prefix), e.g. "Y'v eta not determined:
 * eta = 1 in the 11 runs that determine Y'v; Y'v includes it". Returns the
 * length snprintf would give. */
size_t pmm_select_eta_alias_text(const pmm_select_eta_alias *a, int eq, int style, char *buf,
				 size_t size);

/* The note a model file keeps on the parent's coefficient
 * (docs/model-file.md): the records of r whose parent is column parent, in
 * canonical terms, joined by "; ", each "includes vn: eta = 1 in the 11 runs
 * that determine v" (eta^k for k > 1, and " (RMS variation 0.31 %)" when
 * spread is not negligible). "" when there is none. Returns the length
 * snprintf would give. */
size_t pmm_select_eta_note(const pmm_select_result *r, size_t parent, char *buf, size_t size);

/* Entry which (0, 1, ...) of such a note into *a (child, parent columns
 * (size_t)-1; parent_term is left as it is: the note belongs to it). Returns
 * PMM_OK, or PMM_ENOTFOUND when the note has no such entry (any other text,
 * NULL). */
int pmm_select_eta_note_parse(const char *note, size_t which, pmm_select_eta_alias *a);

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
 * forced in too. Every method, PMM_SELECT_NONE included, first folds the
 * eta-children of constant eta into their parents (pmm_select_eta_alias:
 * not forced-in children of eligible parents, in named table designs
 * never), and says so in the first step's why. A rank-deficient candidate
 * set is not an error for the searches (aliased terms are dropped first,
 * and said so); for PMM_SELECT_NONE it is PMM_ESINGULAR with the fit still
 * returned. */
int pmm_select(const pmm_design *d, const pmm_select_opts *o, pmm_select_result **out,
	       pmm_error *err);
void pmm_select_result_free(pmm_select_result *r);

#endif
