/* pmm/campaignfit.h: the whole-campaign fit: X, Y and N for every condition
 * (h/T, Fn) of a campaign from all its modes, with term selection, giving the
 * model file the simulators read (pmm/model.h).
 *
 * Two procedures (docs/campaign-fit.md):
 * - sequential (the paper's): the static modes A and B give the terms without
 *   accelerations or yaw rate (velocity, rudder and propeller terms); those
 *   are then held fixed and the dynamic modes C-F give the rest (added mass,
 *   yaw-rate and cross-coupling terms) from their harmonic rows, with the
 *   static terms' contribution subtracted from the responses;
 * - joint: the steady rows of A, B and the harmonic rows of C-F of a
 *   condition stacked into one design, all terms selected together, and the
 *   chosen model solved by the sparse path (SuiteSparseQR).
 * Runs flagged by the harmonic analysis are left out and listed. */
#ifndef PMM_CAMPAIGNFIT_H
#define PMM_CAMPAIGNFIT_H

#include <pmm/condition.h>
#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/design.h>
#include <pmm/model.h>
#include <pmm/pureerror.h>
#include <pmm/select.h>

enum pmm_fit_procedure { PMM_FIT_SEQUENTIAL = 0, PMM_FIT_JOINT = 1, PMM_FIT_PROCEDURE_COUNT };
/* "sequential", "joint": _parse gives the procedure (-1 if unknown), _name
 * the name (NULL out of range). */
int pmm_campaign_fit_procedure_parse(const char *s);
const char *pmm_campaign_fit_procedure_name(int procedure);

#define PMM_FIT_MAX_TERMS 64

struct pmm_campaign_fit;

typedef struct pmm_campaign_fit_opts {
	int procedure;              /* PMM_FIT_SEQUENTIAL (default) or PMM_FIT_JOINT */
	pmm_select_opts sel;        /* selection, applied per equation and stage */
	const pmm_term *terms[3];   /* candidate terms per equation, NULL: eq. (5) */
	size_t nterms[3];
	int K[3];                   /* harmonics of the dynamic rows per equation (2, 3, 3) */
	int nthreads;               /* threads for the analysis of the runs, 1..PMM_MAX_THREADS
				     * (default 1; the result does not depend on it) */
	int one;                    /* fit only the condition keyed (h_T, fn) (pmm_campaign_condition_find
				     * resolves a name) */
	double h_T, Fn;
	/* called once the conditions are formed, before any fit (NULL: none);
	 * f holds the runs and the conditions with their spans, no stage yet */
	void (*formed)(void *user, const struct pmm_campaign_fit *f);
	void *user;
} pmm_campaign_fit_opts;

void pmm_campaign_fit_default(pmm_campaign_fit_opts *o);

/* One regression of the procedure. */
typedef struct pmm_fit_stage {
	int eq;
	char name[16];              /* "static", "dynamic" or "joint" */
	pmm_design *design;
	pmm_select_result *sel;
	pmm_regress_result *final;  /* the chosen model's fit (joint: sparse path) */
	unsigned char *chosen;      /* per design column: in the chosen model */
	pmm_pure_error pe;          /* the repeat runs' pure error of its rows, and whether it
				     * replaced the regression's estimate (pmm/pureerror.h) */
} pmm_fit_stage;

/* The chosen model's fit of a stage (the joint stage's sparse one, else the
 * selection's chosen step): its coefficients in the order of the chosen
 * columns. Borrowed. */
const pmm_regress_result *pmm_campaign_fit_stage_result(const pmm_fit_stage *s);

/* What a condition holds, over its unflagged runs: the runs per mode and
 * the range of the measured mean speed U (m/s), of eta, of the drift angle
 * beta (rad), the rudder angle delta (rad) and the yaw rate r' (prime), the
 * dynamic runs sampled over a cycle of their fitted motion (as the model's
 * tested range). */
enum { PMM_SPAN_U, PMM_SPAN_ETA, PMM_SPAN_BETA, PMM_SPAN_DELTA, PMM_SPAN_R, PMM_SPAN_COUNT };
typedef struct pmm_condition_span {
	size_t nmode[PMM_MODE_COUNT];   /* by pmm_mode_index */
	size_t nflagged;                /* its runs left out by the analysis's flags */
	double lo[PMM_SPAN_COUNT], hi[PMM_SPAN_COUNT];
} pmm_condition_span;

typedef struct pmm_fit_condition {
	double h_T, Fn, U;          /* the key (pmm/condition.h) and the mean measured speed */
	char name[PMM_NAME_MAX];    /* the [condition NAME], "" for a condition formed from runs */
	char label[PMM_NAME_MAX + 40]; /* for messages (pmm_campaign_condition_label) */
	double U0, n0;              /* its reference speed and propeller rate (NAN: none) */
	pmm_condition_span span;
	int regime;                 /* PMM_REGIME_AHEAD, or PMM_REGIME_ASTERN when every run of
				     * the condition has eta < 0 (propeller reversed;
				     * pmm_condition_regime): then only X is fitted, on its
				     * terms in eta alone (X'0, X'eta, X'eta eta of eq. (5)), and
				     * the model gets an astern overlay */
	size_t nruns;
	char note[480];             /* "" when fitted; else why the condition was left out (an
				     * astern condition without candidates in eta or steady runs,
				     * no equation the data determine): then it has no model
				     * condition */
	char eq_note[3][800];       /* "" or why equation e was left out (a stage with no more
				     * rows than candidate terms: the counts and the missing
				     * modes); the other equations are fitted */
	char eq_partial[3][800];    /* "" or which candidate terms of equation e no run of the
				     * condition identifies (no dynamic runs): fitted without them */
	pmm_fit_stage stage[3][2];  /* per equation, up to two stages */
	int nstage[3];
	size_t model_index;         /* condition index in the model; (size_t)-1 when left out */
} pmm_fit_condition;

/* The span of condition (h_T, fn) over res[0..n) (its flagged runs only
 * counted). */
void pmm_condition_span_of(const pmm_run_result *res, size_t n, double h_T, double fn, pmm_condition_span *s);

/* What a stage of equation eq over terms[0..p) lacks, for its note: the
 * condition's runs per mode and the modes without runs that identify one of
 * the terms (steady modes when steady, dynamic ones when dynamic):
 * "runs: A 1; missing modes: B (static rudder)". Returns buf. */
char *pmm_condition_lacks(const pmm_condition_span *s, int eq, const pmm_term *terms, size_t p, int steady,
			  int dynamic, char *buf, size_t size);

typedef struct pmm_left_out {
	char id[PMM_NAME_MAX];
	unsigned flags;
} pmm_left_out;

typedef struct pmm_campaign_fit {
	size_t ncond;
	pmm_fit_condition *cond;
	size_t nleft;
	pmm_left_out *left;
	pmm_model *model;           /* owned; one condition per (h/T, Fn) */
	size_t nrun;                /* the campaign's runs */
	pmm_run_result *run;        /* owned: the analysis of every run, by run index
				     * (flagged runs included), for the stages that
				     * reuse it (bootstrap, remedies) */
} pmm_campaign_fit;

/* Fits campaign c. *out is owned by the caller (pmm_campaign_fit_free).
 * A condition or an equation the data cannot determine (a stage with no
 * more rows than candidate terms) is left out with its note (eq_note, note)
 * and the rest is fitted; PMM_EDATA when no condition remains.
 * Errors: those of the run analysis (bad input), PMM_EDATA when o->one keys
 * no condition or the forces still include the inertia
 * (a model file needs hydrodynamic coefficients), PMM_ESINGULAR for collinear
 * terms without selection; err says which condition, equation and stage. */
int pmm_campaign_fit_run(const pmm_campaign *c, const pmm_campaign_fit_opts *o,
			 pmm_campaign_fit **out, pmm_error *err);
void pmm_campaign_fit_free(pmm_campaign_fit *f);

/* The chosen coefficients of condition cond: every stage's chosen columns,
 * equation by equation (X, Y, N), stage by stage, in design order. */
size_t pmm_campaign_fit_ncoef(const pmm_campaign_fit *f, size_t cond);

/* The chosen model of condition cond of fit f (of campaign c with options o)
 * fitted again, without selection, on the run results res[0..c->nrun), e.g.
 * the runs analysed again with perturbed inputs. The rows are those of the
 * fit: the runs f used (their flags and condition in f->run decide, so a run
 * whose perturbed speed moves its Froude number keeps its place); the
 * procedure is f's (sequential: the dynamic responses less the refitted
 * static terms; joint: the weights made again). coef[0..ncoef) receives the
 * coefficients in pmm_campaign_fit_ncoef's order, NaN for an aliased one.
 * With res = f->run the fit's own values come back (to rounding). Codes:
 * PMM_EINVAL, PMM_ENOMEM, the regression's (PMM_EDATA). */
int pmm_campaign_fit_refit(const pmm_campaign *c, const pmm_campaign_fit_opts *o,
			   const pmm_campaign_fit *f, size_t cond, const pmm_run_result *res,
			   double *coef, pmm_error *err);

/* The same refit for many evaluations: the rows of condition cond kept per
 * run (the harmonic components of every term its stages use), so that after
 * run i's result changed only run i's terms are computed again
 * (pmm_campaign_fit_rows_update) and put back (pmm_campaign_fit_rows_restore, to the results
 * the rows were made from); pmm_campaign_fit_rows_solve then gives what
 * pmm_campaign_fit_refit gives on the same results, bit for bit. The object
 * holds c, o and f borrowed; one object per thread. */
typedef struct pmm_fit_rows pmm_fit_rows;
int pmm_campaign_fit_rows_new(const pmm_campaign *c, const pmm_campaign_fit_opts *o, const pmm_campaign_fit *f,
		     size_t cond, const pmm_run_result *res, pmm_fit_rows **out, pmm_error *err);
void pmm_campaign_fit_rows_free(pmm_fit_rows *rw);
int pmm_campaign_fit_rows_update(pmm_fit_rows *rw, const pmm_run_result *r, size_t run);
void pmm_campaign_fit_rows_restore(pmm_fit_rows *rw, size_t run);
int pmm_campaign_fit_rows_solve(const pmm_fit_rows *rw, const pmm_run_result *res, double *coef, pmm_error *err);

/* The analysis of every run of c, as the campaign fit made it and keeps it
 * (fit->run, c->nrun results by run index); NULL, with err set, when fit is
 * not a fit of c (another number of runs, or another run at an index). */
const pmm_run_result *pmm_campaign_fit_runs(const pmm_campaign *c, const pmm_campaign_fit *fit, pmm_error *err);

/* The static terms of a sequential fit rebuilt on its dynamic rows: when
 * the static coefficients change (a bootstrap resample, a ridge fit) the
 * dynamic responses change with them, y_dyn' = y_dyn + H (b_static -
 * b_static'). H (d->n x nterm, row-major) = the terms held[0..nterm) on the
 * rows of design d (each row's run, kind and harmonic: the term's harmonic
 * components over the run's measured cycle, as the design builds its
 * columns), from the run results res (indexed like the rows' run). Codes:
 * PMM_OK, PMM_ENOMEM, PMM_EDATA (a row kind that cannot be rebuilt). */
int pmm_campaign_fit_held_columns(const pmm_design *d, const pmm_run_result *res, const pmm_term *held,
				  size_t nterm, double *H);

#endif
