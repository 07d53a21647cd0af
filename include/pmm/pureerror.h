/* pmm/pureerror.h: the precision that repeat runs show, beside the
 * regression's. Runs that repeat one test point (pmm/repeats.h) give, per
 * point, the scatter of what the point measures, without a model in
 * between; pooled over the points of a fit's rows it is the pure-error
 * variance (Draper & Smith, "Applied Regression Analysis", 2.1: the
 * lack-of-fit test):
 *   s_pe^2 = sum_points sum_runs (y_ij - ybar_i)^2 / sum_points (m_i - 1),
 * with its degrees of freedom nu_pe = sum (m_i - 1), taken per row kind (the
 * steady mean, and each harmonic component of a dynamic run).
 *
 * The rule (docs/statistics.md, "Repeat runs"): where s_pe^2 exceeds the
 * residual mean square s^2 of the fit of that equation and condition, the
 * fit's precision is restated with it: SE_j = sqrt(s_pe^2 [(X'X)^-1]_jj),
 * t_j = b_j / SE_j, p and the critical value tT on nu_pe degrees of
 * freedom, F = (MSS / df_model) / s_pe^2 against FT(df_model, nu_pe). Where
 * s^2 is the larger the regression's estimate is kept. */
#ifndef PMM_PUREERROR_H
#define PMM_PUREERROR_H

#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/design.h>
#include <pmm/regress.h>

struct pmm_campaign_fit;

/* Labels the results res[0..n) of campaign c by test point: results of runs
 * that repeat one another (pmm_repeats_find with the default tolerances,
 * over the runs with use[k] != 0; use may be NULL: all) get the same label,
 * the campaign index of their group's first run; a result whose run has no
 * repeat among them, or is not used, gets (size_t)-1. Returns the number of
 * repeated points, or 0 (also when out of memory: then no repeats). */
size_t pmm_repeat_labels(const pmm_campaign *c, const pmm_run_result *res, size_t n,
			 const unsigned char *use, size_t *label);

/* One repeated test point: its runs and, per response component (0 the
 * steady mean; a dynamic point also 1 in-phase and 2 out-of-phase first
 * harmonic) and force (X', Y', N'), the mean and the sample standard
 * deviation over its runs (prime system). */
typedef struct pmm_repeat_point {
	size_t nrun;
	const size_t *run;     /* indices into res (borrowed from the set) */
	int ncomp;             /* 1 steady, 3 dynamic */
	double mean[3][3];     /* [component][X', Y', N'] */
	double sd[3][3];
	double dof;            /* nrun - 1 */
} pmm_repeat_point;

typedef struct pmm_repeat_set {
	size_t npoint;
	pmm_repeat_point *point;
	size_t *runs;          /* storage of the points' run lists */
	double dof;            /* pure-error degrees of freedom: sum of nrun - 1 */
} pmm_repeat_set;

/* The repeated points among res[0..n) by label (pmm_repeat_labels), in the
 * order of their first result. *out is owned by the caller
 * (pmm_repeat_set_free). PMM_ENOMEM, PMM_EINVAL. */
int pmm_repeat_points(const pmm_run_result *res, size_t n, const size_t *label, pmm_repeat_set **out);
void pmm_repeat_set_free(pmm_repeat_set *s);

/* The pure error of a design's rows. */
typedef struct pmm_pure_error {
	double ss;          /* pooled within-point sum of squares of the responses */
	double dof;         /* its degrees of freedom, sum over points and row kinds of m - 1 */
	double var;         /* ss / dof; NAN when dof == 0 */
	size_t npoint;      /* repeated points among the rows (with two rows or more of one kind) */
	double resid_var;   /* the fit's residual mean square s^2 it was compared with (NAN: none) */
	double resid_dof;   /* and its degrees of freedom */
	int used;           /* 1: var > s^2, the fit's statistics were restated with it */
} pmm_pure_error;

/* Pools the pure error of d's rows: rows of runs with one label
 * (label[row.run] != (size_t)-1) and one row kind and harmonic (steady
 * means, mean/cos k/sin k harmonic components; time rows are not pooled)
 * form a point. PMM_ENOMEM, PMM_EINVAL. */
int pmm_pure_error_rows(const pmm_design *d, const size_t *label, pmm_pure_error *pe);

/* The rule: when pe->var > fit's s^2 (and both are defined), restates fit's
 * SEs, t, p, confidence limits, tT, F, its p and FT with pe->var on pe->dof
 * degrees of freedom (s, RSS, R^2 and the coefficients are unchanged), and
 * sets pe->used. Fills pe->resid_var and pe->resid_dof either way. Returns
 * pe->used. */
int pmm_pure_error_apply(pmm_regress_result *fit, pmm_pure_error *pe);

/* The rule on every stage of a campaign fit f of campaign c (res: the
 * analysis of every run, by run index): each stage's rows pooled by the
 * repeats among the unflagged runs, stage->pe filled, and the stage's chosen
 * fit (and the joint stage's sparse one) restated where the pure error is
 * the larger. Called by pmm_campaign_fit_run before the model is built, so
 * that the model file's SE and t follow. PMM_ENOMEM. */
int pmm_campaign_fit_pure_error(const pmm_campaign *c, const pmm_run_result *res,
				struct pmm_campaign_fit *f);

#endif
