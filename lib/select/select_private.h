/* select_private.h: what the parts of the term-selection module share. The
 * common part (select.c) checks the options, applies the parity rule,
 * resolves forced terms, hierarchy parents and aliased columns into one
 * context, and fits and records models; the searches (select_step.c:
 * backward, forward, stepwise; select_subsets.c: all subsets) only decide
 * which model comes next. */
#ifndef PMM_SELECT_PRIVATE_H
#define PMM_SELECT_PRIVATE_H

#include <pmm/select.h>

#include <stddef.h>

/* private to libpmm: not exported from the shared library */
#pragma GCC visibility push(hidden)

/* How the models of a path are refitted (select_refit.c): from the updated
 * QR where the rows make it pay (n (p+1)^2 >= PMM_SELECT_UPDATE_WORK_),
 * always from scratch, or always from the update (the tests). */
enum { PMM_REFIT_AUTO_ = 0, PMM_REFIT_SCRATCH_ = 1, PMM_REFIT_UPDATED_ = 2 };
#define PMM_SELECT_UPDATE_WORK_ 65536.0

typedef struct pmm_select_ctx_ {
	const pmm_design *d;
	pmm_select_opts o;        /* defaults resolved */
	size_t n, p;
	unsigned char *elig;      /* may be in a model: not forced out, not aliased */
	unsigned char *forced;    /* forced in, closed under hierarchy */
	size_t *par;              /* parents of column j: par[j * PMM_F_COUNT + i] */
	unsigned char *npar;      /* number of parents of column j */
	pmm_regress_ws *ws;       /* RSS of subsets (forward, stepwise) */
	pmm_select_result *res;   /* the path being built */
	size_t cap;               /* allocated steps */
	double *xs;               /* n x p scratch: a subset's columns */
	const char **names;       /* p scratch: a subset's names */
	size_t *cols;             /* p scratch: a subset's column indices */
	unsigned char *tmp;       /* p scratch: a proposed model */
	double rss_full;          /* the model of all eligible columns */
	size_t df_full;
	int exhaustive;           /* subsets: enumerate every subset (no bounds) */
	int rss_only;             /* subsets: record the kept models without refits */
	int refit;                /* PMM_REFIT_AUTO_, _SCRATCH_ or _UPDATED_ */
	pmm_regress_result *full; /* the fit of all eligible columns, until a step takes it */
	struct pmm_qrup_ *up;     /* the visited model's QR, updated (select_refit.c) */
	double *css, *uss;        /* p: column SS about the mean and about zero */
	double *tri;              /* (p+1)^2 scratch: a model's triangle */
	double *r0, *scale;       /* R of [X D^-1 y] and D when there is no workspace */
	char start_note[200];     /* aliased columns dropped, closures, etc. */
	pmm_error *err;
} pmm_select_ctx_;

/* Runs the selection without refusing p_remove < p_enter (so that tests
 * can show the cycle guard at work); otherwise as pmm_select. */
int pmm_select_run_(const pmm_design *d, const pmm_select_opts *o,
		    pmm_select_result **out, pmm_error *err);

/* As pmm_select_run_, with the all-subsets search enumerating every
 * subset instead of branch and bound: the reference of the tests. */
int pmm_select_run_exhaustive_(const pmm_design *d, const pmm_select_opts *o,
			       pmm_select_result **out, pmm_error *err);

/* As pmm_select_run_, for all subsets by an RSS criterion only: the search
 * alone, what R's leaps::regsubsets returns (the best models of each size
 * and their RSS), for a like-for-like benchmark. The kept models are
 * recorded as steps without a fit (fit NULL), each with its BIC
 * (n ln(RSS/n) + k ln n) as criterion and its RSS in why; the chosen model
 * is the smallest BIC. */
/* As pmm_select, with every model refitted from scratch (no updated
 * factorisation): the reference of the tests and the "before" of
 * bench_select. */
int pmm_select_run_scratch_(const pmm_design *d, const pmm_select_opts *o,
			    pmm_select_result **out, pmm_error *err);

/* As pmm_select, with every model the refinement rule allows refitted from
 * the updated QR whatever the size of the design (the tests). */
int pmm_select_run_updated_(const pmm_design *d, const pmm_select_opts *o,
			    pmm_select_result **out, pmm_error *err);

int pmm_select_run_rss_only_(const pmm_design *d, const pmm_select_opts *o,
			     pmm_select_result **out, pmm_error *err);

/* Number of columns in. */
size_t pmm_select_count_(const unsigned char *in, size_t p);

/* 1 if column j may leave model in under the hierarchy rule (no column in
 * has j as a parent) and is not forced in. */
int pmm_select_removable_(const pmm_select_ctx_ *c, const unsigned char *in, size_t j);

/* 1 if column j may join model in: eligible, not in, and (hierarchy) its
 * parents are in. */
int pmm_select_addable_(const pmm_select_ctx_ *c, const unsigned char *in, size_t j);

/* snprintf that truncates quietly: why texts are for people, and a long
 * list of names may not fit. */
void pmm_select_text_(char *buf, size_t size, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* Index of the step whose model equals in, or -1. */
long pmm_select_visited_(const pmm_select_result *r, const unsigned char *in);

/* Fits model in (dense, full statistics) and appends it to the path with
 * changed/added, the deciding statistic and its p-value, and why (printf
 * style). */
int pmm_select_push_(pmm_select_ctx_ *c, const unsigned char *in, int changed,
		     int added, double stat, double p_value, const char *fmt, ...)
	__attribute__((format(printf, 7, 8)));

/* Fits model in into *fit (the caller owns it): from the updated
 * factorisation (pmm_select_refit_) where c->refit allows and the
 * refinement rule does not ask for the fit from scratch. */
int pmm_select_fit_(pmm_select_ctx_ *c, const unsigned char *in,
		    pmm_regress_result **fit);

/* The fit of model in (ri: its input to the dense engine, X aside) from
 * the factorisation of the last model refitted, updated to in. *fit is
 * NULL (and PMM_OK returned) when the model must be fitted from scratch:
 * by c->refit, or by the refinement rule (then *refine is 1).
 * Codes of pmm_regress_dense. */
int pmm_select_refit_(pmm_select_ctx_ *c, const unsigned char *in,
		      const pmm_regress_input *ri, pmm_regress_result **fit, int *refine);
void pmm_select_refit_free_(pmm_select_ctx_ *c);

/* When the models are refitted from the updated QR and its model is in:
 * sets *rss to the RSS of in with column j toggled (j < 0: in itself; NaN
 * when the column to add is collinear with in) and returns 1; else 0. */
int pmm_select_refit_rss_(pmm_select_ctx_ *c, const unsigned char *in, long j, double *rss);

/* The position of column j among the coefficients of model in. */
size_t pmm_select_coef_index_(const unsigned char *in, size_t j);

/* The searches. Each leaves the path in c->res and sets res->chosen/why. */
int pmm_select_backward_(pmm_select_ctx_ *c);
int pmm_select_forward_(pmm_select_ctx_ *c, int both_ways);
int pmm_select_subsets_(pmm_select_ctx_ *c);

#pragma GCC visibility pop

#endif
